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

status=0
step() {
  local name=$1 start rc=0
  shift
  start=$(date +%s)
  echo "ci-reliability: $name: $*"
  "$@" || rc=$?
  echo "ci-reliability: $name: exit $rc, $(($(date +%s) - start)) s wall"
  [ "$rc" -eq 0 ] || status=1
}

step asan "$root/scripts/sanitize.sh" asan
step tsan "$root/scripts/sanitize.sh" tsan
step fuzz "$root/scripts/fuzz.sh" "$fuzz_seconds" bvh_fuzz config_fuzz archive_fuzz
[ "$status" -eq 0 ] && echo "ci-reliability: all clean" || echo "ci-reliability: FAILED" >&2
exit "$status"
