// Segmentation throughput: forward kinematics + KCS (substructure centroids in the root
// frame, greedy boundaries per substructure, merge) of the 31-joint MotionBuilder-style
// skeleton of cmu-13_26.bvh, its 3029 frames tiled to 102 986 (≥ 100k), at 1 and 2
// threads. items/s = frames/s (issue 3 target: ≥ 1 million frames/s on 2 cores).
//
//   build-*/perf/bench_segment --benchmark_min_time=2

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/segment/kcs.hpp"
#include "engine/segment/skeleton_profile.hpp"
#include "io/config/profiles.hpp"
#include "io/motion/motion_file.hpp"

namespace {

constexpr int kCopies = 34;

/// cmu-13_26 with its frames repeated kCopies times, read once per process.
const mv::Motion& long_stream() {
  static const mv::Motion motion = [] {
    const mv::Motion one = mv::io::read_motion_file(std::string(MV_SAMPLE_DATA_DIR) + "/cmu-13_26.bvh");
    mv::Motion tiled = one;
    tiled.frames.resize(one.frames.rows() * kCopies, one.frames.cols());
    for (int c = 0; c < kCopies; ++c) tiled.frames.middleRows(c * one.frames.rows(), one.frames.rows()) = one.frames;
    return tiled;
  }();
  return motion;
}

/// FK + KCS with the default options (as segmentation.cpp's kcs_segments does).
std::vector<mv::MergedBoundary> fk_and_kcs(const mv::Motion& motion, const mv::ResolvedProfile& profile,
                                           double threshold, int window, int gap) {
  const std::vector<Eigen::MatrixX3d> centroids = mv::substructure_centroids(motion, profile, 0);
  std::vector<std::vector<int>> boundaries(centroids.size());
  tbb::parallel_for(std::size_t{0}, centroids.size(),
                    [&](std::size_t s) { boundaries[s] = mv::kcs_boundaries(centroids[s], threshold, window); });
  return mv::merge_boundaries(boundaries, gap, motion.frame_count());
}

void BM_SegmentKcs(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const mv::Motion& motion = long_stream();
  const mv::ResolvedProfile profile = mv::resolve_profile(motion.skeleton, mv::io::builtin_profiles());
  const mv::KcsOptions options;
  const double threshold = options.threshold * mv::body_height(motion.skeleton);
  const double fps = motion.fps();
  const int window = static_cast<int>(std::lround(options.window_s * fps));
  const int gap = static_cast<int>(std::lround(options.merge_gap_s * fps));
  std::size_t boundaries = 0;
  for (auto _ : state) {
    const std::vector<mv::MergedBoundary> merged = fk_and_kcs(motion, profile, threshold, window, gap);
    boundaries = merged.size();
    benchmark::DoNotOptimize(merged.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * motion.frame_count());
  state.counters["joints"] = motion.skeleton.joint_count();
  state.counters["frames"] = motion.frame_count();
  state.counters["boundaries"] = static_cast<double>(boundaries);
}
BENCHMARK(BM_SegmentKcs)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// Forward kinematics alone (centroids, no boundary search), for the profile of the cost.
void BM_SubstructureCentroids(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const mv::Motion& motion = long_stream();
  const mv::ResolvedProfile profile = mv::resolve_profile(motion.skeleton, mv::io::builtin_profiles());
  for (auto _ : state) {
    const std::vector<Eigen::MatrixX3d> centroids = mv::substructure_centroids(motion, profile, 0);
    benchmark::DoNotOptimize(centroids.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * motion.frame_count());
}
BENCHMARK(BM_SubstructureCentroids)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
