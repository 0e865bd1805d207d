#!/usr/bin/env bash
# Installs the Debian packages shearzone needs. Idempotent: does nothing when
# everything is present. Needs root (apt-get) only when something is missing.
set -euo pipefail
PKGS=(build-essential cmake pkg-config
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      libhdf5-dev zlib1g-dev libgsl-dev libomp-dev libopenmpi-dev openmpi-bin
      clang libclang-rt-14-dev
      python3 python3-matplotlib python3-numpy
      python3-dev python3-h5py python3-pandas python3-pytest python3-setuptools pybind11-dev)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
