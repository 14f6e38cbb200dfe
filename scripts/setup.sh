#!/usr/bin/env bash
# Installs every Debian 12 package ArmLab needs to build, test and run. Idempotent.
set -euo pipefail
PACKAGES=(
  cmake g++ make pkg-config ccache ninja-build
  qt6-base-dev qt6-charts-dev qt6-svg-dev libqt6opengl6-dev qt6-qpa-plugins
  libeigen3-dev libopenscenegraph-dev openscenegraph libosmesa6-dev libgl1-mesa-dri libgl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libdsdp-dev liblapack-dev libblas-dev
  libmuparser-dev nlohmann-json3-dev liborocos-kdl-dev libmatio-dev
  liburdfdom-dev libtinyxml2-dev libkdl-parser-dev libdart-dev libdart-utils-urdf-dev
  xvfb xauth imagemagick x11-utils
  libtbb-dev libopenmpi-dev openmpi-bin libnlopt-cxx-dev
  octave python3-scipy poppler-utils librsvg2-bin
  clang libclang-rt-14-dev
  libmujoco-dev  # bench/mujoco only (armlab_bench_mujoco); the build skips it without MuJoCo
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
