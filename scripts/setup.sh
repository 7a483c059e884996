#!/usr/bin/env bash
# Installs everything fragsim needs to build, test and run, from Debian 12's packages.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libcairo2-dev libsqlite3-dev
  libopenmpi-dev openmpi-bin gnuplot-nox
  libgtest-dev libgmock-dev libbenchmark-dev python3 clang libomp-dev valgrind
  chromium ffmpeg
  help2man dpkg-dev
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest python3-matplotlib
  python3-vtk9 python3-ase
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
echo "setup: all packages present"
