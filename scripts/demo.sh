#!/usr/bin/env bash
# The README's main job: installs, builds, and runs motionvocab on the bundled sample data.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
bin=${MV_BUILD_DIR:-$root/build}/motionvocab
out=${MV_DEMO_OUT:-$root/out/demo}
mkdir -p "$out"
archive="$out/archive.h5"
rm -f "$archive"

echo "== ingest data/sample/ into $archive"
status=0
"$bin" ingest --archive "$archive" "$root/data/sample" || status=$?
[ "$status" -le 2 ] || exit "$status"
echo "== inspect"
"$bin" inspect "$archive"
