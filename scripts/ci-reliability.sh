#!/usr/bin/env bash
# Reliability checks for CI (issue #11): the whole suite under ASan+UBSan, the parallel
# stages under TSan, and a short libFuzzer smoke of every target. Prints each step's wall
# time; exits non-zero on any sanitizer report, failing test or fuzz crash.
# Usage: scripts/ci-reliability.sh [fuzz seconds per target, default 60]
# The archive fuzzer's seeds are made by the regular build's binary (build/motionvocab, as
# scripts/test.sh leaves it; MV_BINARY overrides); run scripts/test.sh first.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
fuzz_seconds=${1:-60}
export MV_BINARY=${MV_BINARY:-$root/build/motionvocab}
[ -x "$MV_BINARY" ] || echo "ci-reliability: no $MV_BINARY; archive_fuzz starts without archive seeds" >&2

# MV_CI_DEADLINE (epoch seconds, set by .ci/run): a step that would not finish before it,
# by the estimate given with the step, is skipped with a message instead of run, so a slow
# runner reports less rather than overrunning CI's time limit (which would fail everything).
deadline=${MV_CI_DEADLINE:-}
status=0
skipped=()
step() {
  local name=$1 estimate=$2 start rc=0
  shift 2
  start=$(date +%s)
  if [ -n "$deadline" ] && [ $((start + estimate)) -gt "$deadline" ]; then
    echo "ci-reliability: $name: SKIPPED, $((deadline - start)) s left before MV_CI_DEADLINE and the step takes about $estimate s"
    skipped+=("$name")
    return 0
  fi
  echo "ci-reliability: $name: $*"
  "$@" || rc=$?
  echo "ci-reliability: $name: exit $rc, $(($(date +%s) - start)) s wall"
  [ "$rc" -eq 0 ] || status=1
}

# Estimates, with margin: a cold build and run of each on the 2-core machine under load,
# 2026-12-17 (docs/reliability.md): asan 31 min, tsan 20 min, fuzz 9 min. A skipped step is
# reported, not failed: the nightly `scripts/ci-reliability.sh` (no deadline) runs everything.
step asan 2400 "$root/scripts/sanitize.sh" asan
step tsan 1600 "$root/scripts/sanitize.sh" tsan
step fuzz $((600 + 3 * fuzz_seconds)) "$root/scripts/fuzz.sh" "$fuzz_seconds" bvh_fuzz config_fuzz archive_fuzz
if [ "$status" -ne 0 ]; then
  echo "ci-reliability: FAILED" >&2
elif [ ${#skipped[@]} -gt 0 ]; then
  echo "ci-reliability: clean, but not run for lack of time: ${skipped[*]}"
else
  echo "ci-reliability: all clean"
fi
exit "$status"
