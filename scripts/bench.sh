#!/usr/bin/env bash
# The performance regression suite: one JSON result file per run.
#
#   scripts/bench.sh [--quick] [-o RESULT.json] [--readme]
#   scripts/bench.sh --readme-from RESULT.json      (only rewrite docs/performance.md tables)
#
# What it measures (perf/README.md has the details):
#   kernels   perf/bench_suite, one thread: instructions per iteration under callgrind
#             (fixed iteration count, exactly repeatable) and wall-time repetitions;
#   e2e       the demo config on data/sample, and (full mode) a generated paper-scale stream
#             (`motionvocab generate`, 12.5 min at 30 Hz) with configs/paper.yaml, per stage;
#   peers     (full mode) scikit-learn's Isomap on identical inputs, perf/peers/isomap_vs_sklearn.sh.
# --quick: small sizes, fewer repetitions, no paper-scale stream, no peers (CI smoke, < 2 min).
# --readme: afterwards rewrite the tables between the bench markers in docs/performance.md.
#
# Environment: MV_BUILD_DIR (default build/), MV_BENCH_NO_BUILD=1 (use the binaries as they
# are), MV_BENCH_SLOWDOWN (test-only, perf/harness.hpp), MV_BENCH_KERNELS (space-separated
# subset of kernel names below), MV_BENCH_NO_E2E=1.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
python=/usr/bin/python3
mode=full
out=""
readme=0
readme_from=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) mode=quick ;;
    -o|--output) out="$2"; shift ;;
    --readme) readme=1 ;;
    --readme-from) readme_from="$2"; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
  shift
done
if [ -n "$readme_from" ]; then
  exec "$python" "$root/perf/bench_result.py" readme --result "$readme_from" --readme "$root/docs/performance.md"
fi
[ -n "$out" ] || out="$root/out/bench/$mode.json"
mkdir -p "$(dirname "$out")"

build=${MV_BUILD_DIR:-$root/build}
suite="$build/perf/bench_suite"
bin="$build/motionvocab"
if [ "${MV_BENCH_NO_BUILD:-0}" != 1 ]; then
  [ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"$(nproc)" --target bench_suite motionvocab >/dev/null
fi
[ -x "$suite" ] || { echo "bench.sh: no $suite" >&2; exit 1; }
need_binary() { [ -x "$bin" ] || { echo "bench.sh: no $bin (end to end and peers need it)" >&2; exit 1; }; }
command -v valgrind >/dev/null || { echo "bench.sh: valgrind is needed for instruction counts (scripts/setup.sh)" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/mv_bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
log() { echo "bench: $*" >&2; }
log "$mode run, build $build, work $work, load $(cut -d' ' -f1-3 /proc/loadavg)"
load_start=$(cut -d' ' -f1-3 /proc/loadavg)

# ---------------------------------------------------------------------------------------
# Kernels. name | quick benchmark | full benchmark | callgrind iterations quick | full.
# Quick iteration counts are >= 17 so the test-only 6 % slowdown is a whole extra pass
# (round(0.06 × 17) = 1, i.e. 1.059×).
kernels=(
  "bvh_parse           BM_BvhParse/seconds:10           BM_BvhParse/seconds:60           17 3"
  "forward_kinematics  BM_ForwardKinematics/seconds:10  BM_ForwardKinematics/seconds:60  17 5"
  "kcs                 BM_Kcs/seconds:10                BM_Kcs/seconds:60                17 5"
  "spline_normalise    BM_SplineNormalisation/seconds:10 BM_SplineNormalisation/seconds:60 17 5"
  "knn                 BM_Knn/N:50                      BM_Knn/N:200                     17 1"
  "dijkstra            BM_Dijkstra/N:200                BM_Dijkstra/N:1000               17 1"
  "lanczos_mds         BM_LanczosMds/N:200              BM_LanczosMds/N:1000             17 2"
  "sweep_and_prune     BM_SweepAndPrune/N:1000          BM_SweepAndPrune/N:10000         17 5"
  "shepard_sampling    BM_ShepardSampling/N:100         BM_ShepardSampling/N:1000        17 1"
  "synthesis           BM_Synthesis/seconds:60          BM_Synthesis/seconds:120         17 17"
)
if [ "$mode" = quick ]; then reps=3; min_time=0.05; else reps=7; min_time=0.2; fi

: >"$work/kernels.tsv"
names=()
for row in "${kernels[@]}"; do
  read -r name quick_bm full_bm quick_it full_it <<<"$row"
  if [ -n "${MV_BENCH_KERNELS:-}" ] && [[ " $MV_BENCH_KERNELS " != *" $name "* ]]; then continue; fi
  if [ "$mode" = quick ]; then bm=$quick_bm it=$quick_it; else bm=$full_bm it=$full_it; fi
  names+=("$bm")
  log "callgrind $bm × $it"
  MV_BENCH_THREADS=1 MV_BENCH_ITERATIONS=$it valgrind --tool=callgrind --instr-atstart=no \
    --callgrind-out-file="$work/cg_$name.out" "$suite" --benchmark_filter="^$bm/iterations:$it\$" \
    --benchmark_format=json --benchmark_out="$work/cg_$name.json" >"$work/cg_$name.log" 2>&1 \
    || { cat "$work/cg_$name.log" >&2; exit 1; }
  printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$bm" "$it" "$work/cg_$name.out" "$work/cg_$name.json" >>"$work/kernels.tsv"
done

filter=$(IFS='|'; echo "${names[*]}")
log "wall time: ${#names[@]} kernels × $reps repetitions (interleaved)"
MV_BENCH_THREADS=1 "$suite" --benchmark_filter="^($filter)\$" --benchmark_repetitions="$reps" \
  --benchmark_enable_random_interleaving=true --benchmark_min_time="$min_time" \
  --benchmark_format=json --benchmark_out="$work/wall.json" >"$work/wall.log" 2>&1 \
  || { cat "$work/wall.log" >&2; exit 1; }

# ---------------------------------------------------------------------------------------
# End to end. pipeline NAME CONFIG INPUT writes $work/e2e_NAME_<rep>.json: per-stage wall
# seconds. This is the one place that knows how the pipeline is driven: with `motionvocab
# run` (the stage times are its provenance, /runs/<id>) when the binary has it, else the
# stage commands as scripts/demo.sh runs them, each timed here.
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.4f", b - a }'; }

pipeline() {
  local name=$1 config=$2 input=$3 rep=$4
  local dir="$work/e2e_${name}_$rep"
  rm -rf "$dir"; mkdir -p "$dir"
  # The config with this run's input and output (other keys as given).
  "$python" - "$config" "$input" "$dir" >"$dir/config.yaml" <<'EOF'
import sys
lines = [l for l in open(sys.argv[1]).read().splitlines()]
out, skip = [], False
for l in lines:
    if l.startswith("ingest:") or l.startswith("output:"):
        skip = l.startswith("ingest:")
        continue
    if skip and (l.startswith(" ") or not l.strip()):
        continue
    skip = False
    out.append(l)
out += ["ingest:", f"  inputs: [{sys.argv[2]}]", f"output: {sys.argv[3]}/out"]
print("\n".join(out))
EOF
  if "$bin" --help 2>/dev/null | grep -qE "^ +run( |$)"; then  # the binary has `motionvocab run`
    local t0; t0=$(now)
    "$bin" --quiet run "$dir/config.yaml" --progress none >"$dir/log" 2>&1 || { [ $? -le 2 ] || { cat "$dir/log" >&2; exit 1; }; }
    local total; total=$(elapsed "$t0" "$(now)")
    "$python" "$root/perf/provenance_stage_times.py" "$dir/out/archive.h5" |
      "$python" -c 'import json,sys; r=json.load(sys.stdin); r["process_s"]=float(sys.argv[1]); r["driver"]="run"; print(json.dumps(r))' "$total" \
      >"$work/e2e_${name}_$rep.json"
  else
    local a="$dir/archive.h5" t0 t1 t2 t3 t4 status=0
    t0=$(now)
    "$bin" --quiet ingest --archive "$a" "$input" >"$dir/log" 2>&1 || status=$?
    [ "$status" -le 2 ] || { cat "$dir/log" >&2; exit 1; }
    t1=$(now)
    "$bin" --quiet segment --archive "$a" --config "$dir/config.yaml" >>"$dir/log" 2>&1
    t2=$(now)
    "$bin" --quiet derive --archive "$a" --config "$dir/config.yaml" >>"$dir/log" 2>&1
    t3=$(now)
    local sessions
    sessions=$("$bin" inspect "$a" --json | "$python" -c 'import json,sys; print("\n".join(s["name"] for s in json.load(sys.stdin)["sessions"]))')
    for s in $sessions; do
      "$bin" --quiet synth --archive "$a" --session "$s" --every-behavior -o "$dir/synth" --frames 500 --fps 30 >>"$dir/log" 2>&1
    done
    t4=$(now)
    printf '{"driver": "stage commands", "wall_s": %s, "stages": {"ingest": %s, "segment": %s, "derive": %s, "synth": %s}}\n' \
      "$(elapsed "$t0" "$t4")" "$(elapsed "$t0" "$t1")" "$(elapsed "$t1" "$t2")" "$(elapsed "$t2" "$t3")" "$(elapsed "$t3" "$t4")" \
      >"$work/e2e_${name}_$rep.json"
  fi
  rm -rf "$dir"
}

if [ "${MV_BENCH_NO_E2E:-0}" != 1 ]; then
  need_binary
  if [ "$mode" = quick ]; then e2e_reps=1; else e2e_reps=3; fi
  for rep in $(seq 1 "$e2e_reps"); do
    log "e2e demo (configs/demo.yaml on data/sample), repetition $rep"
    pipeline demo "$root/configs/demo.yaml" "$root/data/sample" "$rep"
  done
  if [ "$mode" = full ]; then
    # The paper's scale: one 12.5-minute stream at 30 Hz (~22,600 frames, ~1,100 segments).
    "$bin" --quiet generate --out "$work/paper_stream" --minutes 12.5 --fps 30 --seed 1
    for rep in 1 2; do  # two runs: the stream takes ~1 minute per pass
      log "e2e paper-scale (configs/paper.yaml on a generated 12.5-minute stream), repetition $rep"
      pipeline paper "$root/configs/paper.yaml" "$work/paper_stream" "$rep"
    done
  fi
fi

# ---------------------------------------------------------------------------------------
# Peers: scikit-learn's Isomap on the same inputs as `motionvocab isomap`.
if [ "$mode" = full ] && [ "${MV_BENCH_NO_PEERS:-0}" != 1 ]; then
  need_binary
  log "peers: motionvocab isomap vs scikit-learn Isomap, N = 1000 2000"
  "$root/perf/peers/isomap_vs_sklearn.sh" "$build" "$work/peers" 1000 2000 >"$work/peers.log" 2>&1 \
    || { cat "$work/peers.log" >&2; exit 1; }
fi

"$python" "$root/perf/bench_result.py" assemble --work "$work" --mode "$mode" --root "$root" \
  --load-start "$load_start" --out "$out"
log "wrote $out"
if [ "$readme" = 1 ]; then
  "$python" "$root/perf/bench_result.py" readme --result "$out" --readme "$root/docs/performance.md"
fi
