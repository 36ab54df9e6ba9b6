#!/usr/bin/env bash
# Installs the Debian packages coflux needs (README "Quick start (fresh Debian 12)") when any is missing.
# Safe to run again: it only calls apt-get when dpkg says a package is not installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libhdf5-dev hdf5-tools
  libspdlog-dev libfmt-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  googletest libgtest-dev libbenchmark-dev
  python3 python3-matplotlib python3-h5py python3-numpy python3-paraview python3-meshio
  iproute2
  liggghts libliggghts-dev libopenmpi-dev openmpi-bin
  code-saturne code-saturne-include gfortran
  openssl
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "coflux setup: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
