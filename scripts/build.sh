#!/usr/bin/env bash
# Configures and builds motionvocab (Release by default) into build/.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${MV_BUILD_DIR:-$root/build}
build_type=${MV_BUILD_TYPE:-Release}
# MPI (setup.sh installs OpenMPI) gives `mpirun -np R motionvocab run`; it changes nothing else.
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" -DMV_WITH_MPI=ON "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
