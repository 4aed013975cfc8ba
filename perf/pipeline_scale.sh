#!/usr/bin/env bash
# The batch pipeline at scale (issue #7's benchmark, not CI): a generated archive of
# SESSIONS sessions x MINUTES minutes of 120 Hz capture through `motionvocab run` end to end.
# Records wall time and peak RSS of the whole process (/usr/bin/time -v) and the per-stage
# times from the run's provenance (/runs/<id>/stage_seconds, summed over sessions).
#
#   perf/pipeline_scale.sh [BUILD_DIR] [OUT_DIR]        # default 20 sessions x 6 min = 2 h
#   SESSIONS=4 MINUTES=2 perf/pipeline_scale.sh          # a quick look
#
# Writes OUT_DIR/pipeline_scale.json and prints it. The generated capture is kept in
# OUT_DIR/capture (delete it yourself); the run goes to OUT_DIR/run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
out=${2:-$here/../out/pipeline_scale}
sessions=${SESSIONS:-20}
minutes=${MINUTES:-6}
threads=${THREADS:-0}
bin="$build/motionvocab"
mkdir -p "$out"
if [ ! -f "$out/capture/.complete-$sessions-$minutes" ]; then
  rm -rf "$out/capture"
  "$bin" --quiet generate --out "$out/capture" --sessions "$sessions" --minutes "$minutes" --fps 120 --seed 1
  touch "$out/capture/.complete-$sessions-$minutes"
fi
rm -rf "$out/run"
/usr/bin/time -v "$bin" --quiet run "$here/../configs/demo.yaml" --input "$out/capture" --output "$out/run" \
  --set ingest.grouping=per_directory --set derive.sampling.samples=200 --threads "$threads" --no-report \
  > "$out/run.table" 2> "$out/run.time"
cat "$out/run.table"
wall=$(awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s }' "$out/run.time")
rss=$(awk -F': ' '/Maximum resident set size/ { printf "%.1f", $2 / 1024 }' "$out/run.time")
/usr/bin/python3 - "$out/run/archive.h5" "$wall" "$rss" "$sessions" "$minutes" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" > "$out/pipeline_scale.json" <<'PY'
import json, sys, h5py
path, wall, rss, sessions, minutes, cores, load = sys.argv[1:]
with h5py.File(path, "r") as f:
    run = f["runs"][sorted(f["runs"].keys())[-1]]
    stages = [s.decode() if isinstance(s, bytes) else s for s in run["stages"][()]]
    seconds = run["stage_seconds"][()]
    frames = int(run["session_frames"][()].sum())
    print(json.dumps({
        "sessions": int(sessions), "minutes_per_session": float(minutes), "fps": 120,
        "frames": frames, "hours": frames / 120 / 3600,
        "wall_s": float(wall), "max_rss_mb": float(rss), "cores": int(cores), "load_average": load,
        "stage_seconds_summed_over_sessions": {s: float(seconds[:, i].sum()) for i, s in enumerate(stages)},
        "status": run.attrs["status"].decode() if isinstance(run.attrs["status"], bytes) else run.attrs["status"],
    }, indent=2))
PY
cat "$out/pipeline_scale.json"
