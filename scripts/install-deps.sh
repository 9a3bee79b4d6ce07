#!/usr/bin/env bash
# System packages voxen needs on Debian 12 (run as root): Vulkan on the CPU (lavapipe) with the
# Khronos validation layer, Debian's shaderc/glslang static libraries (linked by
# .cargo/config.toml instead of a source build), Xvfb + winit's X11 libraries for the windowed
# tests, RenderDoc for --capture-frame, and Graphviz (`dot`: the test of `voxen graph --dot`).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
PKGS=(
  mesa-vulkan-drivers libvulkan1 vulkan-validationlayers vulkan-tools
  libshaderc-dev glslang-dev glslc spirv-tools
  xvfb xauth libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon0 libxkbcommon-x11-0
  librenderdoc renderdoccmd
  xdotool g++ make pkg-config graphviz
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Khronos glTF-Validator (used by a test that validates exported glTF files), through Node.js.
if ! command -v node >/dev/null 2>&1; then
  $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
if [ ! -d "$(npm root -g)/gltf-validator" ]; then
  $SUDO npm install -g --no-audit --no-fund gltf-validator@2.0.0-dev.3.10
fi
