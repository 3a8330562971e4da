#!/usr/bin/env bash
# Installs every Debian 12 package Puppetry needs, then configures and builds it in Release.
# Idempotent: apt-get skips what is installed, CMake rebuilds only what changed.
# Usage: scripts/setup.sh [BUILD_DIR] [extra cmake args…]   (default build/)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}; shift || true

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libtomlplusplus-dev libstb-dev
  libmujoco-dev libmujoco-samples libqhull-dev libceres-dev libglfw3-dev libimgui-dev
  libtorch-dev libopenblas0-pthread
  xvfb xauth chromium fonts-dejavu-core  # xauth: xvfb-run needs it, and xvfb only recommends it
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri  # view/: EGL and GL headers, Mesa's software driver (recommends only, else)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build" --parallel "$(nproc)"
