#!/usr/bin/env bash
# Installs everything motionvocab needs from Debian packages. Idempotent: a package
# already present is not reinstalled, and apt-get is skipped when nothing is missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libtbb-dev libeigen3-dev libspectra-dev libhdf5-dev libspdlog-dev libfmt-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libssl-dev hdf5-tools
  valgrind
  clang libclang-rt-14-dev
  openmpi-bin libopenmpi-dev
  esbuild chromium chromium-driver
  python3 python3-numpy python3-sklearn python3-h5py python3-pandas python3-pytest libopenblas0-pthread
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The JS parser checks (tests/js: three.js's BVHLoader) use the machine's Node.js and npm,
# which come with the image's nodejs package; installed from the lock file, only once.
root=$(cd "$(dirname "$0")/.." && pwd)
if [ -f "$root/tests/js/package-lock.json" ] && [ ! -d "$root/tests/js/node_modules" ]; then
  if command -v node >/dev/null && command -v npm >/dev/null; then
    echo "setup: npm ci in tests/js"
    npm ci --prefix "$root/tests/js" --no-audit --no-fund
  else
    echo "setup: node/npm not found; the three.js BVH check will be skipped"
  fi
fi

# The report's 3D player: three.js from web/package-lock.json, bundled by esbuild at build time.
if [ -f "$root/web/package-lock.json" ] && [ ! -d "$root/web/node_modules/three" ]; then
  if command -v npm >/dev/null; then
    echo "setup: npm ci in web"
    npm ci --prefix "$root/web" --no-audit --no-fund
  else
    echo "setup: npm not found; reports will be written without the 3D player"
  fi
fi
