#!/usr/bin/env bash
# Configures and builds motionvocab (Release by default) into build/.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${MV_BUILD_DIR:-$root/build}
build_type=${MV_BUILD_TYPE:-Release}
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
