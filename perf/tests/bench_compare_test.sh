#!/usr/bin/env bash
# CTest (label perf-smoke): scripts/bench-compare's verdicts on synthetic result files whose
# expected outcome follows from the documented rule alone:
#   instructions regressed  <=> new / base - 1 > 5 %;
#   wall time regressed     <=> new / base - 1 > max(5 %, spread(base), spread(new)), judged for
#                               metrics without instruction counts (or with --judge-wall).
#   perf/tests/bench_compare_test.sh scripts/bench-compare
set -euo pipefail
compare=${1:?usage: bench_compare_test.sh path/to/bench-compare}
work=$(mktemp -d "${TMPDIR:-/tmp}/mv_bench_compare_test.XXXXXX")
trap 'rm -rf "$work"' EXIT

# result FILE MODE INSTRUCTIONS WALL_REPETITIONS (comma-separated, ms); INSTRUCTIONS "none"
# makes an end-to-end-like metric with wall time only.
result() {
  /usr/bin/python3 - "$@" <<'PY'
import json, statistics, sys
path, mode, reps = sys.argv[1], sys.argv[2], [float(x) for x in sys.argv[4].split(",")]
median = statistics.median(reps)
wall = {"unit": "ms", "median": median, "min": min(reps), "max": max(reps),
        "spread": (max(reps) - min(reps)) / median, "repetitions": reps}
metric = {"kernel": "k", "wall": wall}
if sys.argv[3] != "none":
    metric["instructions"] = float(sys.argv[3])
json.dump({"schema": "motionvocab-bench/1", "mode": mode,
           "machine": {"id": "test-1c", "load_start": [0.0]}, "git": {"commit": "0" * 40},
           "benchmark_context": {}, "metrics": {"kernel/BM_Test/N:1": metric}}, open(path, "w"))
PY
}

failures=0
# expect CODE DESCRIPTION -- bench-compare arguments
expect() {
  local code=$1 what=$2; shift 2
  local got=0
  "$compare" "$@" >"$work/out" 2>&1 || got=$?
  if [ "$got" -ne "$code" ]; then
    echo "FAIL: $what: exit $got, expected $code"; cat "$work/out"; failures=$((failures + 1))
  else
    echo "ok: $what (exit $got)"
  fi
}

# Base: 1e9 instructions, wall 100 ms with a 10 % spread (95 .. 105).
result "$work/base.json" quick 1e9 95,98,100,101,105
result "$work/same.json" quick 1e9 96,99,100,102,104
result "$work/noise.json" quick 1.0e9 99,103,108,109,112        # wall +8 %: inside the 13 % spread
result "$work/instr4.json" quick 1.04e9 95,98,100,101,105       # instructions +4 %
result "$work/instr6.json" quick 1.06e9 95,98,100,101,105       # instructions +6 %
result "$work/wall20.json" quick 1e9 118,119,120,121,122        # wall +20 %, spread 3 %
result "$work/wall9_tight.json" quick 1e9 108.5,109,109,109.5,110 # base tight below
result "$work/tight.json" quick 1e9 99.5,100,100,100,100.5     # spread 1 %
result "$work/faster.json" quick 0.8e9 70,71,72,73,74
result "$work/full.json" full 1e9 95,98,100,101,105
result "$work/e2e_base.json" quick none 95,98,100,101,105
result "$work/e2e_wall20.json" quick none 118,119,120,121,122
result "$work/e2e_tight.json" quick none 99.5,100,100,100,100.5
result "$work/e2e_wall9_tight.json" quick none 108.5,109,109,109.5,110

expect 0 "identical build, different noise"        "$work/base.json" "$work/same.json"
expect 0 "wall +8 % within the measured spread"   "$work/base.json" "$work/noise.json"
expect 0 "instructions +4 % under the threshold"  "$work/base.json" "$work/instr4.json"
expect 1 "instructions +6 % over the threshold"   "$work/base.json" "$work/instr6.json"
expect 0 "instructions +6 % with --threshold 0.1" "$work/base.json" "$work/instr6.json" --threshold 0.1
expect 0 "kernel wall +20 %, same instructions"   "$work/base.json" "$work/wall20.json"
expect 1 "kernel wall +20 % with --judge-wall"    "$work/base.json" "$work/wall20.json" --judge-wall
expect 1 "end-to-end wall +20 % beyond the noise" "$work/e2e_base.json" "$work/e2e_wall20.json"
expect 0 "end-to-end wall +20 % with --no-wall"   "$work/e2e_base.json" "$work/e2e_wall20.json" --no-wall
expect 1 "end-to-end wall +9 %, two tight runs"   "$work/e2e_tight.json" "$work/e2e_wall9_tight.json"
expect 1 "kernel wall +9 %, tight, --judge-wall"  "$work/tight.json" "$work/wall9_tight.json" --judge-wall
expect 0 "faster"                                 "$work/base.json" "$work/faster.json"
expect 2 "quick against full"                     "$work/base.json" "$work/full.json"
expect 2 "missing file"                           "$work/base.json" "$work/absent.json"

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all bench-compare cases pass"
