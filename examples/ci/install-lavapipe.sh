#!/usr/bin/env bash
# Installs Mesa's lavapipe (software Vulkan) and the Vulkan loader on a Debian/Ubuntu CI
# runner, for `ashlight test`. Installs only what is missing; uses sudo when not root (a
# GitHub-hosted runner) and not otherwise (a container job, GitLab's docker executor).
set -euo pipefail

packages=(libvulkan1 mesa-vulkan-drivers)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    as_root=()
    if [ "$(id -u)" -ne 0 ]; then as_root=(sudo); fi
    export DEBIAN_FRONTEND=noninteractive
    "${as_root[@]}" apt-get update -qq
    "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Render on lavapipe even where a GPU driver is installed: goldens are made on it.
icd=$(ls /usr/share/vulkan/icd.d/lvp_icd.*.json | head -n 1)
echo "lavapipe: $icd"
