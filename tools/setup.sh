#!/usr/bin/env bash
# Installs what ashlight needs on Debian/Ubuntu when it is missing: the Vulkan loader,
# Mesa's lavapipe (software Vulkan), the Khronos validation layers, and the tools the build
# uses. Run as root (or with sudo). Safe to run again: it installs only what is missing.
set -euo pipefail

packages=(libvulkan1 mesa-vulkan-drivers vulkan-validationlayers gcc g++)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -ne 0 ]; then
        echo "tools/setup.sh: missing packages: ${missing[*]} — run this script as root (sudo)" >&2
        exit 1
    fi
    echo "tools/setup.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
    echo "tools/setup.sh: cargo not found — install a Rust toolchain (1.87 or newer) with rustup" >&2
    exit 1
fi
