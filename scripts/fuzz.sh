#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang, ASan+UBSan) into build-fuzz/ and runs
# each one for N seconds (default 60), one at a time, in one process on one core.
# Usage: scripts/fuzz.sh [seconds] [target...]   (targets: bvh_fuzz config_fuzz archive_fuzz)
# Seeds: data/sample (BVH cut to a few frames), tests/data, configs/, the committed
# archive seeds and every earlier crash in tests/data/fuzz-regressions/. New corpus
# entries stay in build-fuzz/corpus/<target>; a crash is written to build-fuzz/crashes/
# and fails the script (turn it into a regression test under tests/data/fuzz-regressions/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(bvh_fuzz config_fuzz archive_fuzz)
build_dir=${MV_FUZZ_BUILD_DIR:-$root/build-fuzz}

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DMV_FUZZ=ON \
  -DMV_BUILD_TESTS=OFF -DMV_BUILD_PERF=OFF "${launcher[@]}" ${MV_CMAKE_ARGS:-} >/dev/null
cmake --build "$build_dir" -j"$(nproc)" --target "${targets[@]}"

# Seed corpus: the whole of the small fixtures; the real BVH takes cut to their hierarchy
# and three frames (big seeds only slow every execution down).
seeds=$build_dir/seeds
rm -rf "$seeds" && mkdir -p "$seeds"/{bvh_fuzz,config_fuzz,archive_fuzz}
cp "$root"/tests/data/bvh/*.bvh "$seeds/bvh_fuzz/"
for f in "$root"/data/sample/*.bvh; do
  awk 'BEGIN{m=0} /^Frames:/{print "Frames: 3"; next} {print} /^Frame Time:/{m=1; n=0; next} m{ if(++n==3) exit }' \
    "$f" >"$seeds/bvh_fuzz/$(basename "$f" .bvh).cut.bvh"
done
cp "$root"/configs/*.yaml "$seeds/config_fuzz/"
# Archive seeds: tiny archives made by a regular build's binary (MV_BINARY, default
# build/motionvocab); without one the archive target starts from the other seeds only.
bin=${MV_BINARY:-$root/build/motionvocab}
if [ -x "$bin" ]; then
  "$bin" --quiet ingest --archive "$seeds/archive_fuzz/bvh.h5" "$root/tests/data/bvh/two_joints_crlf_bom.bvh" || true
  "$bin" --quiet ingest --archive "$seeds/archive_fuzz/amc.h5" --asf "$root/tests/data/asfamc/tiny.asf" \
    "$root/tests/data/asfamc/tiny.amc" || true
  rm -f "$seeds"/archive_fuzz/*.lock
fi
cp "$root"/tests/data/bvh/two_joints_crlf_bom.bvh "$seeds/archive_fuzz/"
for t in bvh_fuzz config_fuzz archive_fuzz; do
  prefix=${t%_fuzz}
  cp "$root"/tests/data/fuzz-regressions/"$prefix"-* "$seeds/$t/" 2>/dev/null || true
done

mkdir -p "$build_dir/crashes"
# Leaks inside third-party libraries we cannot fix (each explained in the file).
export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}
status=0
for t in "${targets[@]}"; do
  corpus=$build_dir/corpus/$t
  mkdir -p "$corpus"
  log=$build_dir/$t.log
  echo "fuzz: $t for ${seconds}s (log $log)"
  # -rss_limit_mb: HDF5 and yaml-cpp allocate from what the bytes claim; 2 GB is the
  # ceiling a nightly job may use. -timeout: a single input taking 10 s is a hang.
  # HDF5 is built without frame pointers: the fast unwinder stops inside it, and lsan.supp's
  # HDF5 entries need the function names above the allocation (slower, so archive_fuzz only).
  # allocator_may_return_null=1: HDF5 mallocs whatever size a damaged header claims and
  # handles NULL, as malloc answers outside ASan (tests/data/fuzz-regressions/README.md).
  asan_options=allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}
  [ "$t" = archive_fuzz ] && asan_options=fast_unwind_on_malloc=0${asan_options:+:$asan_options}
  if ! ASAN_OPTIONS=$asan_options "$build_dir/tests/fuzz/$t" "$corpus" "$seeds/$t" -max_total_time="$seconds" \
      -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$build_dir/crashes/$t-" >"$log" 2>&1; then
    echo "fuzz: $t FAILED; see $log and $build_dir/crashes/"
    grep -E "ERROR|SUMMARY" "$log" | head -5 || true
    status=1
  fi
  grep -E "^#[0-9]+.*(DONE|INITED)|stat::number_of_executed_units" "$log" | tail -3 || true
done
exit $status
