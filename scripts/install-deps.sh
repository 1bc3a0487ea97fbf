#!/usr/bin/env bash
# Installs the system packages gouge needs (Debian 12). This is the one list of
# dependencies: the README, CI and the docs all use this script.
# Idempotent: when every package is present it returns within a second.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build clang-format
  libhdf5-dev hdf5-tools
  libgmsh-dev gmsh
  libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-scipy python3-matplotlib python3-h5py python3-pytest python3-meshio
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
APT_OPTS=(-y -q -o DPkg::Lock::Timeout=600 --no-install-recommends)
$SUDO apt-get -o DPkg::Lock::Timeout=600 update -q
$SUDO apt-get install "${APT_OPTS[@]}" "${missing[@]}"
echo "install-deps: done"
