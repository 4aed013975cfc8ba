#!/usr/bin/env bash
# The derive stage at the paper's scale: one generated stream like the paper's first one
# (12.5 minutes at 30 Hz, about 22,500 frames, all four behaviors), ingested and segmented
# (KCS, defaults) once, then `motionvocab derive --force` timed as a user runs it: the whole
# process (read segments, both ST-Isomap passes, clustering, primitive modules, transitions,
# archive write and commit), wall time and peak RSS from /usr/bin/time -v, REPEATS times
# (default 3; the table gives every run). Target (issue 5): <= 1 s on 2 cores.
#
#   perf/derive_paper_scale.sh [BUILD_DIR] [OUT_DIR]
#
# Also prints the derive summary (segments, primitives, singletons, behaviors, per-pass
# seconds), the archive size and the size of /vocab, so a change in what is stored shows.
# Set MINUTES, FPS, SEED, THREADS or REPEATS to change the run.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build}"
out="${2:-$here/results}"
binary="$build/motionvocab"
[ -x "$binary" ] || { echo "no motionvocab binary at $binary" >&2; exit 1; }
minutes="${MINUTES:-12.5}"
fps="${FPS:-30}"
seed="${SEED:-1}"
threads="${THREADS:-2}"
repeats="${REPEATS:-3}"
mkdir -p "$out"
work="$(mktemp -d "${TMPDIR:-/tmp}/derive_paper_scale.XXXXXX")"
trap 'rm -rf "$work"' EXIT

wall_s() { awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s }' "$1"; }
rss_mb() { awk -F': ' '/Maximum resident set size/ { printf "%.1f", $2 / 1024 }' "$1"; }

"$binary" --quiet generate --out "$work/gen" --minutes "$minutes" --fps "$fps" --seed "$seed" --threads "$threads"
"$binary" --quiet ingest --archive "$work/a.h5" --session paper "$work/gen/session_01"
"$binary" --quiet segment --archive "$work/a.h5" --threads "$threads"
frames="$("$binary" inspect "$work/a.h5" --json | /usr/bin/python3 -c 'import json,sys; j=json.load(sys.stdin); print(j["totals"]["frames"])' 2>/dev/null || echo "?")"

table="| run | wall (s) | max RSS (MB) |"$'\n'"| --- | --- | --- |"
for r in $(seq 1 "$repeats"); do
  /usr/bin/time -v "$binary" --quiet derive --archive "$work/a.h5" --force --threads "$threads" 2> "$work/time.txt"
  table+=$'\n'"| $r | $(wall_s "$work/time.txt") | $(rss_mb "$work/time.txt") |"
done

summary="$(/usr/bin/python3 - "$work/a.h5" <<'EOF'
import h5py, json, sys
with h5py.File(sys.argv[1], "r") as f:
    g = f["/vocab/paper"]
    s = json.loads(g.attrs["summary"])
    stored = 0
    def add(name, obj):
        global stored
        if isinstance(obj, h5py.Dataset):
            stored += obj.id.get_storage_size()
    g.visititems(add)
    print(f"segments {s['segments']}, dofs {s['dofs']}, primitives {s['primitives']} ({s['primitive_singletons']} singletons), "
          f"behaviors {s['behaviors']} ({s['behavior_singletons']} singletons); ST-Isomap passes "
          f"{s['primitive_pass']['seconds']:.3f} s + {s['behavior_pass']['seconds']:.3f} s; /vocab stored {stored / 1e6:.2f} MB")
EOF
)"
size_mb="$(du -m "$work/a.h5" | cut -f1)"
report="# derive, paper-scale stream

$(date -u +%Y-%m-%dT%H:%MZ), $(lscpu | awk -F': +' '/Model name/ { print $2; exit }'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), --threads $threads.
Stream: generated, $minutes min at $fps Hz, seed $seed, $frames frames. $summary; archive $size_mb MB.

$table"
echo "$report" | tee "$out/derive_paper_scale.md"
