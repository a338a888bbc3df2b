#!/usr/bin/env bash
# System packages that um2as's app and its tests need at run time, installed only where
# missing (idempotent, quiet). The core and genmark need none.
#   - libxkbcommon-x11-0, libx11-6, libxcursor1, libxrandr2, libxi6, libgl1, libegl1: the
#     eframe/glow window (winit and glutin load them at run time);
#   - mesa-vulkan-drivers, libvulkan1: CPU rendering (lavapipe) of the egui_kittest snapshots;
#   - xvfb, xauth, imagemagick: the real-window screenshot (scripts/screenshot.sh).
set -euo pipefail
packages=(libxkbcommon-x11-0 libx11-6 libxcursor1 libxrandr2 libxi6 libgl1 libegl1 mesa-vulkan-drivers libvulkan1)
if [ "${1:-}" = "--screenshot" ]; then
  packages+=(xvfb xauth imagemagick x11-apps)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  echo "installing system packages: ${missing[*]}" >&2
  $SUDO apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
