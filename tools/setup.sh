#!/usr/bin/env bash
# Installs what ashlight needs on Debian/Ubuntu when it is missing: the Vulkan loader,
# Mesa's lavapipe (software Vulkan), the Khronos validation layers, the tools the build
# uses, ffmpeg (`ashlight render --video` encodes with it), and what the render-test reports
# are checked with (xmllint for the JUnit XML, headless Chromium for the HTML). Run it as root, or as a user who may use sudo (it
# runs apt-get through sudo then). Safe to run again: it
# installs only what is missing.
set -euo pipefail

packages=(libvulkan1 mesa-vulkan-drivers vulkan-validationlayers gcc g++ libxml2-utils ffmpeg)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
need_browser=1
for b in chromium chromium-browser google-chrome; do
    if command -v "$b" >/dev/null 2>&1; then need_browser=0; fi
done

if [ ${#missing[@]} -gt 0 ] || [ "$need_browser" -eq 1 ]; then
    as_root=()
    if [ "$(id -u)" -ne 0 ]; then
        if ! command -v sudo >/dev/null 2>&1; then
            [ "$need_browser" -eq 1 ] && missing+=(chromium)
            echo "tools/setup.sh: missing packages: ${missing[*]} — run this script as root" >&2
            exit 1
        fi
        as_root=(sudo DEBIAN_FRONTEND=noninteractive)
    fi
    export DEBIAN_FRONTEND=noninteractive
    "${as_root[@]}" apt-get update -qq
    if [ "$need_browser" -eq 1 ]; then
        # Debian's package is chromium; Ubuntu's is chromium-browser.
        if apt-cache show chromium >/dev/null 2>&1; then missing+=(chromium); else missing+=(chromium-browser); fi
    fi
    echo "tools/setup.sh: installing ${missing[*]}"
    "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
    echo "tools/setup.sh: cargo not found — install a Rust toolchain (1.87 or newer) with rustup" >&2
    exit 1
fi
