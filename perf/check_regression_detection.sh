#!/usr/bin/env bash
# The suite catches a real regression and does not cry wolf on noise, measured for real:
#
#   perf/check_regression_detection.sh [OUT_DIR]
#
# Runs the quick kernel suite (scripts/bench.sh --quick, end to end left out) three times on
# the same build: twice as it is (A, B) and once with the test-only MV_BENCH_SLOWDOWN=0.06
# (perf/harness.hpp: every kernel's measured body runs round(0.06 × 17) = 1 extra time in
# 17 iterations, i.e. 1.059× the work; engine/ is untouched). Passes when
#   - A and B have the same instruction counts for every kernel (within 1e-5 relative),
#   - bench-compare A B exits 0 (no regression, wall time included),
#   - bench-compare A SLOW exits 1 with every kernel's instruction count flagged.
# MV_BUILD_DIR selects the build as for scripts/bench.sh. Takes about 3 × 1 minute.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/bench/regression-check}
mkdir -p "$out"
export MV_BENCH_NO_E2E=1
if [ "${MV_CHECK_REUSE:-0}" != 1 ]; then  # MV_CHECK_REUSE=1: judge the files of an earlier run again
  "$root/scripts/bench.sh" --quick -o "$out/a.json"
  export MV_BENCH_NO_BUILD=1
  "$root/scripts/bench.sh" --quick -o "$out/b.json"
  MV_BENCH_SLOWDOWN=0.06 "$root/scripts/bench.sh" --quick -o "$out/slow.json"
fi

status=0
/usr/bin/python3 - "$out/a.json" "$out/b.json" <<'PY' || status=1
import json, sys
a, b = (json.load(open(p))["metrics"] for p in sys.argv[1:3])
# Within 1e-5: counts repeat to a few instructions in 1e8 (Shepard sampling differed by 30 of
# 1.2e8 on 2026-12-17), five orders below the 5 % threshold.
diff = [(k, a[k]["instructions"], b[k]["instructions"]) for k in a
        if "instructions" in a[k] and abs(a[k]["instructions"] - b[k]["instructions"]) > 1e-5 * a[k]["instructions"]]
for k, x, y in diff:
    print(f"FAIL: {k}: instructions differ between two runs of one build: {x} vs {y}")
print("instruction counts repeat (within 1e-5) in A and B" if not diff else f"{len(diff)} kernel(s) not repeatable")
sys.exit(1 if diff else 0)
PY

echo "== A vs B (same build): expect no regression"
code=0; "$root/scripts/bench-compare" "$out/a.json" "$out/b.json" | tee "$out/a_vs_b.txt" || code=$?
[ "$code" -eq 0 ] || { echo "FAIL: two runs of the same build compared as exit $code"; status=1; }

echo "== A vs SLOW (1.06× kernels): expect every kernel flagged"
code=0; "$root/scripts/bench-compare" "$out/a.json" "$out/slow.json" | tee "$out/a_vs_slow.txt" || code=$?
[ "$code" -eq 1 ] || { echo "FAIL: the slowed build compared as exit $code, expected 1"; status=1; }
kernels=$(grep -c '^kernel/.*\[instr\]' "$out/a_vs_slow.txt" || true)
flagged=$(grep '^kernel/.*\[instr\]' "$out/a_vs_slow.txt" | grep -c 'REGRESSION' || true)
[ "$kernels" -gt 0 ] && [ "$flagged" -eq "$kernels" ] || { echo "FAIL: $flagged of $kernels kernels flagged on instructions"; status=1; }

[ "$status" -eq 0 ] && echo "regression detection: PASS ($flagged of $kernels slowed kernels flagged; same build not flagged)" \
  || echo "regression detection: FAIL"
exit "$status"
