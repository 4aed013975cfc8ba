#!/usr/bin/env bash
# The test suite under sanitizers; any report fails the run.
#   scripts/sanitize.sh asan   whole suite, AddressSanitizer + UndefinedBehaviorSanitizer, build-asan/
#   scripts/sanitize.sh tsan   the parallel stages' tests, ThreadSanitizer, build-tsan/
#   scripts/sanitize.sh        both
# Build dirs: MV_ASAN_BUILD_DIR, MV_TSAN_BUILD_DIR. Tests run by ctest (-j nproc).
# Reports go to files in <build dir>/sanitizer-reports/ (log_path), printed at the end: the
# integration tests run the binary with stderr in a file, and a test that only expects a
# non-zero exit would otherwise pass over a report in the child.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
what=${1:-all}
jobs=$(nproc)
launcher=()
status=0
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 -g1, as the sanitizers' manuals advise: line tables are all a report needs, and GCC
# compiles the TBB- and Eigen-heavy files three times faster than at -O2 -g (pipeline.cpp
# with ASan: 57 s against 173 s), which is what lets CI afford these builds.
flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")

# ThreadSanitizer runs the suites of the rooms with TBB-parallel code (engine kernels) and
# the integration tests that drive the parallel stages (ingest's parallel parse, the run
# pipeline's flow graph over sessions, tune's parallel cells, the CLI with its thread budget).
tsan_rooms=${MV_TSAN_ROOMS:-'^(manifold|segment|skeleton|vocab|generator)$'}
tsan_integration=${MV_TSAN_INTEGRATION:-'^(Ingest|Run|StopRequest|IsomapCommand|GlobalVocabulary|GlobalIncremental|Tune)\.'}

run_asan() {
  local dir=${MV_ASAN_BUILD_DIR:-$root/build-asan}
  cmake -S "$root" -B "$dir" "${flags[@]}" -DMV_SANITIZE=address,undefined \
    -DMV_BUILD_PERF=OFF "${launcher[@]}" >/dev/null
  cmake --build "$dir" -j"$jobs"
  # halt_on_error + -fno-sanitize-recover=all (CMakeLists): the first report fails the test.
  local reports=$dir/sanitizer-reports rc=0
  rm -rf "$reports" && mkdir -p "$reports"
  # fast_unwind_on_malloc=0: HDF5 is built without frame pointers, so the fast unwinder stops
  # inside it and lsan.supp's HDF5 entries could not see the function names they name.
  # allocator_may_return_null=1: a damaged file makes HDF5 malloc absurd sizes, and it
  # handles the NULL that malloc returns outside ASan (tests/data/fuzz-regressions/README.md).
  export ASAN_OPTIONS=allocator_may_return_null=1:halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:fast_unwind_on_malloc=0:log_path=$reports/asan
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=$root/tests/sanitizers/ubsan.supp:log_path=$reports/ubsan
  export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp
  (cd "$dir" && ctest --output-on-failure -j"$jobs" --timeout 1800) || rc=$?
  check_reports asan "$reports" "$rc"
}

# Fails (status 1) on a failed ctest ($3) or any report in the files in $2, printing them.
check_reports() {
  local name=$1 reports=$2 rc=$3 files
  # A log holding only LSan's "Suppressions used" table is no report.
  files=$(grep -lE "ERROR: |runtime error|WARNING: ThreadSanitizer" -r "$reports" | sort || true)
  if [ -n "$files" ]; then
    echo "sanitize: $name: $(echo "$files" | wc -l) report file(s) in $reports:"
    for f in $files; do echo "== $f"; head -60 "$f"; done
    status=1
  fi
  [ "$rc" -eq 0 ] || { echo "sanitize: $name: ctest failed (exit $rc)"; status=1; }
  [ -n "$files" ] || [ "$rc" -ne 0 ] || echo "sanitize: $name: clean, no reports"
}

run_tsan() {
  local dir=${MV_TSAN_BUILD_DIR:-$root/build-tsan}
  cmake -S "$root" -B "$dir" "${flags[@]}" -DMV_SANITIZE=thread \
    -DMV_BUILD_PERF=OFF "${launcher[@]}" >/dev/null
  cmake --build "$dir" -j"$jobs" --target test_manifold test_segment test_skeleton test_vocab test_generator \
    test_integration motionvocab tsan_race_canary
  local reports=$dir/sanitizer-reports rc=0
  rm -rf "$reports" && mkdir -p "$reports"
  # First the canary: a race between two loop bodies must be reported, or the annotations
  # that hide oneTBB (engine/parallel/thread_sanitizer.hpp) hide our races too.
  local canary=$dir/race-canary
  rm -rf "$canary" && mkdir -p "$canary"
  TSAN_OPTIONS="log_path=$canary/tsan" "$dir/tests/tsan_race_canary" >/dev/null 2>&1 || true
  if grep -q "WARNING: ThreadSanitizer: data race" -r "$canary" && grep -q "race_canary.cpp" -r "$canary"; then
    echo "sanitize: tsan: the canary's race is reported"
  else
    echo "sanitize: tsan: the canary's race (tests/sanitizers/race_canary.cpp) was NOT reported"
    status=1
  fi
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/sanitizers/tsan.supp:log_path=$reports/tsan"
  (cd "$dir" && ctest --output-on-failure -j"$jobs" --timeout 1800 -L "$tsan_rooms" &&
    ctest --output-on-failure -j"$jobs" --timeout 1800 -L '^integration$' -R "$tsan_integration") || rc=$?
  check_reports tsan "$reports" "$rc"
}

case $what in
  asan) run_asan ;;
  tsan) run_tsan ;;
  all) run_asan; run_tsan ;;
  *) echo "usage: $0 [asan|tsan|all]" >&2; exit 1 ;;
esac
exit $status
