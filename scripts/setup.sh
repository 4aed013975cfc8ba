#!/usr/bin/env bash
# Installs everything motionvocab needs from Debian packages. Idempotent: a package
# already present is not reinstalled, and apt-get is skipped when nothing is missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libtbb-dev libeigen3-dev libspectra-dev libhdf5-dev libspdlog-dev libfmt-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libssl-dev hdf5-tools
  python3 python3-numpy python3-sklearn python3-h5py
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
