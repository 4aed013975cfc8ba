#!/usr/bin/env bash
# Hours-scale methods, measured two ways:
#
#  1. Engine, designed data (bench_hours): N swiss-roll points (mode st), exact vs blockwise
#     (HDF5 scratch file) vs landmark (M landmarks), each in its own process so the peak RSS
#     from /usr/bin/time -v is that method's; agreement computed from the embeddings
#     (blockwise vs exact: max relative difference; landmark vs exact: Procrustes residual,
#     RMS after the best translation + rotation/reflection, as a fraction of the extent).
#     Then the incremental update for an appended APPEND fraction against a full recompute.
#
#  2. Archive (only with ARCHIVE_RUN=1): `motionvocab generate --sessions S --minutes M`,
#     ingest, segment, then `derive --global` with each method forced, wall and peak RSS;
#     the method recorded in /vocab/_global's attributes is printed.
#
#   perf/hours_scale.sh [BUILD_DIR] [OUT_DIR]
#   POINTS=8000 LANDMARKS=500 APPEND=0.01 SESSIONS=4 MINUTES=15 THREADS=2 ARCHIVE_RUN=0
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build}"
out="${2:-$here/results}"
bench="${BENCH:-$build/perf/bench_hours}"
points="${POINTS:-8000}"
landmarks="${LANDMARKS:-500}"
append="${APPEND:-0.01}"
threads="${THREADS:-2}"
mkdir -p "$out"
work="$(mktemp -d "${TMPDIR:-/tmp}/hours_scale.XXXXXX")"
trap 'rm -rf "$work"' EXIT

wall_s() { awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s }' "$1"; }
rss_mb() { awk -F': ' '/Maximum resident set size/ { printf "%.1f", $2 / 1024 }' "$1"; }

echo "| method | N | wall (s) | max RSS (MB) | phases |"
echo "| --- | ---: | ---: | ---: | --- |"
for method in exact blockwise landmark; do
  /usr/bin/time -v "$bench" --points "$points" --method "$method" --landmarks "$landmarks" --scratch "$work" \
    --out "$work/$method.bin" > "$work/$method.txt" 2> "$work/$method.time"
  echo "| $method | $points | $(wall_s "$work/$method.time") | $(rss_mb "$work/$method.time") | $(cut -d' ' -f5- "$work/$method.txt") |"
done
/usr/bin/python3 - "$work" "$points" "$landmarks" <<'PY'
import sys, numpy as np
work, n, m = sys.argv[1], int(sys.argv[2]), sys.argv[3]
load = lambda name: np.fromfile(f"{work}/{name}.bin").reshape(-1, n).T
exact, block, land = load("exact"), load("blockwise"), load("landmark")
print(f"\nblockwise vs exact: max |diff| / max |exact| = {np.abs(block - exact).max() / np.abs(exact).max():.2e}")
a = land - land.mean(0); b = exact - exact.mean(0)
u, _, vt = np.linalg.svd(a.T @ b); aligned = a @ (u @ vt)
extent = (b.max(0) - b.min(0)).max()
print(f"landmark (m = {m}) vs exact: Procrustes RMS residual = {np.sqrt(((aligned - b) ** 2).sum(1).mean()) / extent * 100:.3f} % of the extent")
PY
echo
/usr/bin/time -v "$bench" --points "$points" --append "$append" 2> "$work/append.time"
echo "  (append process: wall $(wall_s "$work/append.time") s, max RSS $(rss_mb "$work/append.time") MB)"

if [ "${ARCHIVE_RUN:-0}" = "1" ]; then
  binary="$build/motionvocab"
  sessions="${SESSIONS:-4}"
  minutes="${MINUTES:-15}"
  "$binary" --quiet generate --out "$work/gen" --sessions "$sessions" --minutes "$minutes" --fps 30 --threads "$threads"
  for dir in "$work"/gen/session_*; do
    "$binary" --quiet ingest --archive "$work/a.h5" --session "$(basename "$dir")" "$dir"
  done
  "$binary" --quiet segment --archive "$work/a.h5" --threads "$threads"
  echo
  echo "archive: $sessions sessions x $minutes minutes at 30 Hz"
  echo "| derive --global method | segments | wall (s) | max RSS (MB) | recorded method |"
  echo "| --- | ---: | ---: | ---: | --- |"
  for method in exact blockwise landmark; do
    /usr/bin/time -v "$binary" --quiet derive --archive "$work/a.h5" --global --force --threads "$threads" \
      --set global.method="$method" --set global.landmarks="$landmarks" 2> "$work/g-$method.time"
    info="$(/usr/bin/python3 -c '
import h5py, json, sys
g = h5py.File(sys.argv[1], "r")["/vocab/_global"]
m = g.attrs["primitive_method"]  # fixed-length strings read as bytes
print(json.loads(g.attrs["summary"])["segments"], m.decode() if isinstance(m, bytes) else m)' "$work/a.h5")"
    echo "| $method | ${info% *} | $(wall_s "$work/g-$method.time") | $(rss_mb "$work/g-$method.time") | ${info#* } |"
  done
fi
