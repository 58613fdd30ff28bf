#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds, tests and benchmarks with (README,
# "Dependencies" says why each one is there). Skips apt entirely when everything is present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libglm-dev libopenmesh-dev libopenimageio-dev openimageio-tools catch2 libtbb-dev
  libcli11-dev nlohmann-json3-dev
  libembree-dev
  clang libclang-rt-14-dev clang-format
  libegl-dev libgl1-mesa-dri libegl-mesa0 libepoxy-dev
  gnuplot-nox
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
