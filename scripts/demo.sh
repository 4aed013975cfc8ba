#!/usr/bin/env bash
# The README's main job: installs, builds, and runs motionvocab on the bundled sample data
# (configs/demo.yaml: ingest -> segment -> derive -> synth -> report, resumable).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
bin=${MV_BUILD_DIR:-$root/build}/motionvocab
out=${MV_DEMO_OUT:-$root/out/demo}
cd "$root"  # the demo config's paths are relative to the repository

status=0
"$bin" run configs/demo.yaml --output "$out" "$@" || status=$?
[ "$status" -le 2 ] || exit "$status"
echo "== inspect"
"$bin" inspect "$out/archive.h5"
echo "== done: archive $out/archive.h5, synthesised BVH under $out/synth/"
[ ! -f "$out/report/index.html" ] || echo "   report: file://$out/report/index.html"
[ "$status" -eq 0 ] || echo "note: some inputs were rejected (exit $status), the rest completed"
exit "$status"
