#!/usr/bin/env bash
# The one place that lists the Debian 12 packages passivearm needs. Installs only what is missing.
# Usage (as root): scripts/setup-debian.sh
# The peer libraries (libmujoco-dev, liborocos-kdl-dev) are for the tests that check the model
# and the plant against them and the benchmarks' peer rows; a build without them leaves those
# parts out.
set -euo pipefail

if [ $# -gt 0 ]; then
  echo "setup-debian: expected no argument, got '$1'" >&2
  exit 2
fi

packages=(
  build-essential cmake git
  libeigen3-dev libceres-dev libsundials-dev libhdf5-dev
  libyaml-cpp-dev libcli11-dev libbenchmark-dev openmpi-bin libopenmpi-dev libgtest-dev libgmock-dev
  python3 python3-dev python3-numpy python3-matplotlib python3-h5py python3-yaml python3-pil ffmpeg
  pybind11-dev python3-pybind11 python3-pytest
  clang libclang-rt-14-dev
  libmujoco-dev liborocos-kdl-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup-debian: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup-debian: expected to run as root (apt-get), got uid $(id -u)" >&2
  exit 2
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
