#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
start=$(date +%s)
"$root/scripts/build.sh"
echo "test: build $(($(date +%s) - start)) s wall"
build_dir=${MV_BUILD_DIR:-$root/build}
cd "$build_dir"
start=$(date +%s)
ctest --output-on-failure -j"$(nproc)" --timeout 600
echo "test: ctest $(($(date +%s) - start)) s wall"
