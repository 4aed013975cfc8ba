#!/usr/bin/env bash
# motionvocab isomap against scikit-learn's Isomap on identical inputs, in one run.
#
#   perf/peers/isomap_vs_sklearn.sh [BUILD_DIR] [OUT_DIR] [N ...]
#
# For every N (default 1000 2000 4000 8000): N points of dimension 2700 (100 frames x 27
# DOFs), k = 8, 2 dims. Generates the input once (PREFIX.h5 for motionvocab, PREFIX.npy for
# scikit-learn, the same float64 values), then measures
#   motionvocab: the whole process, `motionvocab isomap --input PREFIX.h5:/points` in spatial
#                mode, wall time and max RSS from /usr/bin/time -v;
#   scikit-learn: Isomap(n_neighbors=8, n_components=2).fit_transform as a user runs it
#                (fit time from inside Python; peak RSS of the whole Python process);
# and checks that the two embeddings agree (Procrustes). Writes OUT_DIR/isomap_vs_sklearn.md
# (a Markdown table) and OUT_DIR/isomap_vs_sklearn.json. Set MV_ONLY=1 to skip scikit-learn
# (e.g. for N = 20000). Needs /usr/bin/python3 with python3-sklearn and python3-h5py; say
# which BLAS numpy used (the table does): Debian's libopenblas0-pthread, not the reference BLAS.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../build}"
out="${2:-$here/results}"
shift $(( $# >= 2 ? 2 : $# )) || true
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(1000 2000 4000 8000)
python=/usr/bin/python3
peer="$here/sklearn_isomap.py"
binary="$build/motionvocab"
[ -x "$binary" ] || { echo "no motionvocab binary at $binary" >&2; exit 1; }
mkdir -p "$out"
work="$(mktemp -d "${TMPDIR:-/tmp}/isomap_vs_sklearn.XXXXXX")"
trap 'rm -rf "$work"' EXIT

# Field of /usr/bin/time -v output: wall seconds and max RSS in MB.
wall_s() { awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s }' "$1"; }
rss_mb() { awk -F': ' '/Maximum resident set size/ { printf "%.1f", $2 / 1024 }' "$1"; }

cpu="$(lscpu | awk -F': +' '/Model name/ { print $2; exit }')"
cores="$(nproc)"
rows_json=()
table="| N | motionvocab wall (s) | motionvocab max RSS (MB) | scikit-learn fit (s) | scikit-learn peak RSS (MB) | speed-up | memory ratio | agreement |
| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
blas="not run"
for n in "${sizes[@]}"; do
  prefix="$work/points_$n"
  echo "== N = $n: generating" >&2
  "$python" "$peer" generate --n "$n" --out "$prefix"
  echo "== N = $n: motionvocab" >&2
  /usr/bin/time -v "$binary" --quiet isomap --input "$prefix.h5:/points" --output "$work/mv_$n.csv" \
    --mode spatial --k 8 --dims 2 --summary >"$work/mv_$n.json" 2>"$work/mv_$n.time"
  mv_wall="$(wall_s "$work/mv_$n.time")"
  mv_rss="$(rss_mb "$work/mv_$n.time")"
  cp "$work/mv_$n.json" "$out/motionvocab_summary_$n.json"
  if [ "${MV_ONLY:-0}" = 1 ]; then
    table+="
| $n | $mv_wall | $mv_rss | – | – | – | – | – |"
    rows_json+=("{\"n\": $n, \"motionvocab_wall_s\": $mv_wall, \"motionvocab_max_rss_mb\": $mv_rss}")
    continue
  fi
  echo "== N = $n: scikit-learn" >&2
  /usr/bin/time -v "$python" "$peer" fit --input "$prefix.npy" --k 8 --dims 2 \
    --embedding "$work/sk_$n.npy" >"$work/sk_$n.json" 2>"$work/sk_$n.time"
  sk_fit="$("$python" -c "import json,sys; print(round(json.load(open(sys.argv[1]))['fit_s'], 3))" "$work/sk_$n.json")"
  sk_rss="$(rss_mb "$work/sk_$n.time")"
  blas="$("$python" -c "import json,sys; print(json.load(open(sys.argv[1]))['blas'])" "$work/sk_$n.json")"
  agreement="$("$python" "$peer" compare "$work/mv_$n.csv" "$work/sk_$n.npy" | "$python" -c "import json,sys; print('%.1e' % json.load(sys.stdin)['max_abs_difference_over_extent'])")"
  speedup="$(awk -v a="$sk_fit" -v b="$mv_wall" 'BEGIN { printf "%.1f", a / b }')"
  memory="$(awk -v a="$mv_rss" -v b="$sk_rss" 'BEGIN { printf "%.2f", a / b }')"
  table+="
| $n | $mv_wall | $mv_rss | $sk_fit | $sk_rss | ${speedup}x | $memory | $agreement |"
  rows_json+=("{\"n\": $n, \"motionvocab_wall_s\": $mv_wall, \"motionvocab_max_rss_mb\": $mv_rss, \"sklearn_fit_s\": $sk_fit, \"sklearn_peak_rss_mb\": $sk_rss, \"speedup\": $speedup, \"memory_ratio\": $memory, \"max_abs_difference_over_extent\": $agreement}")
  rm -f "$prefix.npy" "$prefix.h5"
done

{
  echo "motionvocab isomap (whole process, HDF5 input, spatial mode, k = 8, 2 dims) vs scikit-learn"
  echo "$("$python" -c 'import sklearn; print(sklearn.__version__)') Isomap fit, D = 2700. Machine: $cpu, $cores cores;"
  echo "numpy BLAS: $blas. Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)."
  echo "Agreement: max |Procrustes-aligned difference| / extent of scikit-learn's embedding."
  echo
  echo "$table"
} >"$out/isomap_vs_sklearn.md"
{
  echo "{\"machine\": \"$cpu\", \"cores\": $cores, \"blas\": \"$blas\", \"rows\": ["
  for i in "${!rows_json[@]}"; do
    [ "$i" -gt 0 ] && echo ","
    echo -n "  ${rows_json[$i]}"
  done
  echo "]}"
} >"$out/isomap_vs_sklearn.json"
cat "$out/isomap_vs_sklearn.md"
