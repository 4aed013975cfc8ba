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
echo "== segment (Kinematic Centroid Segmentation, spline-normalised to 100 frames)"
"$bin" segment --archive "$archive" --config "$root/configs/demo.yaml"
echo "== derive (spatio-temporal Isomap -> primitives -> behaviors)"
"$bin" derive --archive "$archive" --config "$root/configs/demo.yaml"
echo "== inspect"
"$bin" inspect "$archive"
echo "== synthesise every behavior of every session"
for session in $("$bin" inspect "$archive" --json | python3 -c 'import json,sys; print("\n".join(s["name"] for s in json.load(sys.stdin)["sessions"]))'); do
  "$bin" synth --archive "$archive" --session "$session" --every-behavior -o "$out/synth" --frames 500 --fps 30
done
echo "== done: archive $archive, synthesised BVH under $out/synth/"
[ "$status" -eq 0 ] || echo "note: some inputs were rejected (exit $status), the rest completed"
exit "$status"
