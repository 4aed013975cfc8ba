#!/usr/bin/env bash
# The test suite under sanitizers; any report fails the run.
#   scripts/sanitize.sh asan   whole suite, AddressSanitizer + UndefinedBehaviorSanitizer, build-asan/
#   scripts/sanitize.sh tsan   the parallel stages' tests, ThreadSanitizer, build-tsan/
#   scripts/sanitize.sh        both
# Build dirs: MV_ASAN_BUILD_DIR, MV_TSAN_BUILD_DIR. Tests run by ctest (-j nproc).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
what=${1:-all}
jobs=$(nproc)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

# ThreadSanitizer runs the suites of the rooms with TBB-parallel code (engine kernels) and
# the integration tests that drive the parallel stages (ingest's parallel parse, the CLI
# with its thread budget).
tsan_rooms=${MV_TSAN_ROOMS:-'^(manifold|segment|skeleton|vocab|generator)$'}
tsan_integration=${MV_TSAN_INTEGRATION:-'^(Ingest|StopRequest|IsomapCommand)\.'}

run_asan() {
  local dir=${MV_ASAN_BUILD_DIR:-$root/build-asan}
  cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMV_SANITIZE=address,undefined \
    -DMV_BUILD_PERF=OFF "${launcher[@]}" >/dev/null
  cmake --build "$dir" -j"$jobs"
  # halt_on_error + -fno-sanitize-recover=all (CMakeLists): the first report fails the test.
  export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp
  (cd "$dir" && ctest --output-on-failure -j"$jobs" --timeout 1800)
}

run_tsan() {
  local dir=${MV_TSAN_BUILD_DIR:-$root/build-tsan}
  cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMV_SANITIZE=thread \
    -DMV_BUILD_PERF=OFF "${launcher[@]}" >/dev/null
  cmake --build "$dir" -j"$jobs" --target test_manifold test_segment test_skeleton test_vocab test_generator \
    test_integration motionvocab
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/sanitizers/tsan.supp"
  (cd "$dir" && ctest --output-on-failure -j"$jobs" --timeout 1800 -L "$tsan_rooms" &&
    ctest --output-on-failure -j"$jobs" --timeout 1800 -L '^integration$' -R "$tsan_integration")
}

case $what in
  asan) run_asan ;;
  tsan) run_tsan ;;
  all) run_asan; run_tsan ;;
  *) echo "usage: $0 [asan|tsan|all]" >&2; exit 1 ;;
esac
