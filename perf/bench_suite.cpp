// The performance regression suite (scripts/bench.sh): one benchmark per kernel of the
// pipeline, each at a quick size (CI smoke, a few ms) and a realistic size (the paper's
// scale), every input generated deterministically in-process:
//
//   motion      engine/generator: a CMU-like 31-joint subject at 120 Hz (seed 1), the
//               "seconds" argument long; BVH text is that motion written by io/motion.
//   segments    N points of 100 frames × 27 DOFs = 2700-D, smooth functions of three latent
//               parameters plus noise (what perf/peers/sklearn_isomap.py generates): a
//               connected k = 8 graph, like the segments of one activity.
//   blobs       3-D Gaussian blobs (the embedding sweep-and-prune sees).
//   vocabulary  derived (engine only) from a generated 30 Hz stream, "seconds" long.
//
// Random numbers come from mt19937_64 with portable transforms (no std::*_distribution,
// whose output differs between standard libraries). Every kernel is timed through
// perf/harness.hpp: MV_BENCH_THREADS, MV_BENCH_ITERATIONS and MV_BENCH_SLOWDOWN apply.
//
//   build-*/perf/bench_suite --benchmark_filter='BM_Knn/N:1000$'

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/cluster/sweep_and_prune.hpp"
#include "engine/generator/generator.hpp"
#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/mds.hpp"
#include "engine/manifold/neighborhood_graph.hpp"
#include "engine/manifold/neighbors.hpp"
#include "engine/segment/kcs.hpp"
#include "engine/segment/segmentation.hpp"
#include "engine/segment/skeleton_profile.hpp"
#include "engine/segment/unwrap.hpp"
#include "engine/skeleton/forward_kinematics.hpp"
#include "engine/synth/synthesis.hpp"
#include "engine/vocab/primitive_module.hpp"
#include "engine/vocab/vocabulary.hpp"
#include "io/config/profiles.hpp"
#include "io/motion/bvh.hpp"
#include "perf/harness.hpp"

namespace {

// ---------------------------------------------------------------------------------------
// Portable random numbers.

double uniform_open(std::mt19937_64& rng) {  // (0, 1]: log() below stays finite
  return (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;
}

double normal(std::mt19937_64& rng) {  // Box-Muller, one value per call
  const double radius = std::sqrt(-2.0 * std::log(uniform_open(rng)));
  return radius * std::cos(2.0 * std::numbers::pi * uniform_open(rng));
}

/// A per-size cache: inputs are built once per process, outside the timed region.
template <class T, class Make>
const T& cached(std::int64_t key, Make make) {
  static std::map<std::int64_t, std::unique_ptr<T>> cache;
  auto& slot = cache[key];
  if (!slot) slot = std::make_unique<T>(make());
  return *slot;
}

// ---------------------------------------------------------------------------------------
// Motion: generated capture.

mv::Motion generated_motion(double seconds, double fps) {
  mv::GeneratorOptions options;
  options.minutes_per_stream = seconds / 60.0;
  options.fps = fps;
  options.seed = 1;
  mv::Motion motion = mv::generate_stream(options, 0, 0).motion;
  // The generator finishes the last behavior; cut to the requested length so the size is
  // exactly the argument.
  const auto frames = static_cast<Eigen::Index>(std::lround(seconds * fps));
  if (motion.frames.rows() > frames) motion.frames.conservativeResize(frames, Eigen::NoChange);
  return motion;
}

const mv::Motion& motion_120hz(std::int64_t seconds) {
  return cached<mv::Motion>(seconds, [&] { return generated_motion(static_cast<double>(seconds), 120.0); });
}

const mv::ResolvedProfile& profile_of(const mv::Motion& motion) {
  static const mv::ResolvedProfile profile = mv::resolve_profile(motion.skeleton, mv::io::builtin_profiles());
  return profile;
}

void BM_BvhParse(benchmark::State& state) {
  const std::string& text =
      cached<std::string>(state.range(0), [&] { return mv::io::format_bvh(motion_120hz(state.range(0))); });
  mv::perf::measure(state, [&] {
    mv::Motion motion = mv::io::parse_bvh(text, "generated.bvh");
    benchmark::DoNotOptimize(motion.frames.data());
  });
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}

void BM_ForwardKinematics(benchmark::State& state) {
  const mv::Motion& motion = motion_120hz(state.range(0));
  std::vector<int> joints(static_cast<std::size_t>(motion.skeleton.joint_count()));
  for (std::size_t j = 0; j < joints.size(); ++j) joints[j] = static_cast<int>(j);
  mv::JointPositionsOptions options;
  options.in_root_frame = true;
  mv::perf::measure(state, [&] {
    const Eigen::MatrixXd positions = mv::joint_positions(motion, joints, options);
    benchmark::DoNotOptimize(positions.data());
  });
  state.SetItemsProcessed(state.iterations() * motion.frame_count());
}

/// KCS as segmentation.cpp runs it: substructure centroids (FK in the root frame), greedy
/// boundaries per substructure, merge.
void BM_Kcs(benchmark::State& state) {
  const mv::Motion& motion = motion_120hz(state.range(0));
  const mv::ResolvedProfile& profile = profile_of(motion);
  const mv::KcsOptions options;
  const double threshold = options.threshold * mv::body_height(motion.skeleton);
  const int window = static_cast<int>(std::lround(options.window_s * motion.fps()));
  const int gap = static_cast<int>(std::lround(options.merge_gap_s * motion.fps()));
  std::size_t boundaries = 0;
  mv::perf::measure(state, [&] {
    const std::vector<Eigen::MatrixX3d> centroids = mv::substructure_centroids(motion, profile, 0);
    std::vector<std::vector<int>> per_substructure(centroids.size());
    for (std::size_t s = 0; s < centroids.size(); ++s)
      per_substructure[s] = mv::kcs_boundaries(centroids[s], threshold, window);
    const std::vector<mv::MergedBoundary> merged = mv::merge_boundaries(per_substructure, gap, motion.frame_count());
    boundaries = merged.size();
    benchmark::DoNotOptimize(merged.data());
  });
  state.SetItemsProcessed(state.iterations() * motion.frame_count());
  state.counters["boundaries"] = static_cast<double>(boundaries);
}

/// Spline normalisation of every KCS segment of the stream to 100 frames, all channels.
void BM_SplineNormalisation(benchmark::State& state) {
  struct Input {
    Eigen::MatrixXd angles;
    std::vector<mv::Segment> segments;
  };
  const Input& input = cached<Input>(state.range(0), [&] {
    const mv::Motion& motion = motion_120hz(state.range(0));
    mv::SegmentOptions options;
    const mv::SessionSegmentation session =
        mv::segment_session(std::span<const mv::Motion>(&motion, 1), profile_of(motion), options);
    Input in;
    in.angles = motion.frames.cast<double>();
    mv::unwrap_degrees(in.angles);
    in.segments = session.streams.at(0).segments;
    return in;
  });
  mv::perf::measure(state, [&] {
    const Eigen::MatrixXf normalized = mv::normalize_segments(input.angles, input.segments, 100);
    benchmark::DoNotOptimize(normalized.data());
  });
  state.counters["segments"] = static_cast<double>(input.segments.size());
  state.counters["channels"] = static_cast<double>(input.angles.cols());
}

// ---------------------------------------------------------------------------------------
// Segments: the manifold kernels' input.

constexpr int kFrames = 100;
constexpr int kDofs = 27;

/// `latent` (optional) receives each point's three latent parameters.
mv::PointMatrix latent_segments(Eigen::Index n, std::uint64_t seed, Eigen::MatrixX3d* latent = nullptr) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd w(9, kDofs);
  for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = normal(rng);
  Eigen::VectorXd freq(kDofs), phase0(kDofs);
  for (int j = 0; j < kDofs; ++j) {
    freq[j] = 0.5 + 1.5 * uniform_open(rng);
    phase0[j] = 2 * std::numbers::pi * uniform_open(rng);
  }
  mv::PointMatrix p(n, kFrames * kDofs);
  if (latent) latent->resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d z(uniform_open(rng), uniform_open(rng), uniform_open(rng));
    if (latent) latent->row(i) = z.transpose();
    for (int j = 0; j < kDofs; ++j) {
      const double phase = phase0[j] + 2.0 * z.dot(w.block<3, 1>(0, j));
      const double amplitude = 20.0 + 10.0 * std::tanh(z.dot(w.block<3, 1>(3, j)));
      const double offset = 15.0 * std::sin(z.dot(w.block<3, 1>(6, j)));
      for (int f = 0; f < kFrames; ++f) {
        const double t = double(f) / (kFrames - 1);
        p(i, f * kDofs + j) =
            amplitude * std::sin(2 * std::numbers::pi * freq[j] * t + phase) + offset + 0.05 * normal(rng);
      }
    }
  }
  return p;
}

/// The Dijkstra and MDS input graph without running the engine's kNN: each point's k
/// nearest in the 3-D latent space, weighted by the true 2700-D distance. (Under valgrind
/// the engine's AVX2 Gram kernel is slow, its FMAs being emulated; this keeps the setup of
/// the other kernels cheap there. BM_Knn measures the engine's kNN itself.)
mv::GraphEdges latent_knn_edges(const mv::PointMatrix& points, const Eigen::MatrixX3d& latent, int k) {
  mv::GraphEdges edges;
  const Eigen::Index n = points.rows();
  std::vector<std::pair<double, Eigen::Index>> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j)
      order[static_cast<std::size_t>(j)] = {(latent.row(i) - latent.row(j)).squaredNorm(), j};
    std::partial_sort(order.begin(), order.begin() + k + 1, order.end());
    for (int r = 0; r < k + 1; ++r) {
      const Eigen::Index j = order[static_cast<std::size_t>(r)].second;
      if (j != i) edges.spatial.push_back({i, j, (points.row(i) - points.row(j)).norm()});
    }
  }
  return edges;
}

struct ManifoldInput {
  mv::PointMatrix points;
  mv::NeighborhoodGraph graph;
  mv::GeodesicMatrix geodesics;
};

const ManifoldInput& manifold_input(std::int64_t n) {
  return cached<ManifoldInput>(n, [&] {
    ManifoldInput in;
    Eigen::MatrixX3d latent;
    in.points = latent_segments(n, 7, &latent);
    in.graph = mv::build_neighborhood_graph(n, latent_knn_edges(in.points, latent, 8));
    mv::GeodesicResult g = mv::geodesic_distances(in.graph);
    if (g.status != mv::GeodesicStatus::ok) throw std::runtime_error("geodesics: " + g.message);
    in.geodesics = std::move(g.distances);
    return in;
  });
}

void BM_Knn(benchmark::State& state) {
  const ManifoldInput& in = manifold_input(state.range(0));
  mv::perf::measure(state, [&] {
    const mv::Neighborhoods nb = mv::find_neighborhoods(in.points, mv::SequenceLayout(in.points.rows()), {});
    benchmark::DoNotOptimize(nb.indices.data());
  });
}

void BM_Dijkstra(benchmark::State& state) {
  const ManifoldInput& in = manifold_input(state.range(0));
  mv::perf::measure(state, [&] {
    mv::GeodesicResult g = mv::geodesic_distances(in.graph);
    if (g.status != mv::GeodesicStatus::ok) state.SkipWithError(g.message.c_str());
    benchmark::DoNotOptimize(g.distances.data());
  });
  state.counters["edges"] = static_cast<double>(in.graph.edge_count());
}

void BM_LanczosMds(benchmark::State& state) {
  const ManifoldInput& in = manifold_input(state.range(0));
  Eigen::Index products = 0;
  mv::perf::measure(state, [&] {
    const mv::MdsResult r = mv::classical_mds(in.geodesics, {});
    products = r.summary.matrix_vector_products;
    benchmark::DoNotOptimize(r.embedding.data());
  });
  state.counters["products"] = static_cast<double>(products);
}

// ---------------------------------------------------------------------------------------
// Blobs: sweep-and-prune, and the embedding Shepard sampling draws in.

/// 40 blobs, centres uniform in [0, 10]^3, spreads 0.1 .. 0.5; each point picks a blob.
Eigen::MatrixXd gaussian_blobs(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  constexpr int kBlobs = 40;
  Eigen::MatrixXd centres(kBlobs, 3);
  Eigen::VectorXd spread(kBlobs);
  for (int b = 0; b < kBlobs; ++b) {
    for (int d = 0; d < 3; ++d) centres(b, d) = 10.0 * uniform_open(rng);
    spread(b) = 0.1 + 0.4 * uniform_open(rng);
  }
  Eigen::MatrixXd points(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int b = static_cast<int>(rng() % kBlobs);
    for (int d = 0; d < 3; ++d) points(i, d) = centres(b, d) + spread(b) * normal(rng);
  }
  return points;
}

void BM_SweepAndPrune(benchmark::State& state) {
  const Eigen::MatrixXd& points =
      cached<Eigen::MatrixXd>(state.range(0), [&] { return gaussian_blobs(state.range(0), 2024); });
  mv::SweepAndPruneOptions options;  // the primitives' 0.02 × RMS radius
  mv::Clustering clustering;
  mv::perf::measure(state, [&] {
    clustering = mv::cluster_sweep_and_prune(points, options);
    benchmark::DoNotOptimize(clustering.label.data());
  });
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["clusters"] = clustering.cluster_count;
}

/// Primitive modules for N segments in 20-exemplar primitives: 200 Shepard-interpolated
/// samples each (paper §4.2), 2700-D trajectories.
void BM_ShepardSampling(benchmark::State& state) {
  struct Input {
    Eigen::MatrixXd embedding;
    std::vector<int> primitive_of;
    int primitives = 0;
    Eigen::MatrixXf vectors;
    std::vector<double> durations;
  };
  const Input& in = cached<Input>(state.range(0), [&] {
    const Eigen::Index n = state.range(0);
    Input input;
    input.embedding = gaussian_blobs(n, 11);
    input.primitives = static_cast<int>(n / 20);
    for (Eigen::Index i = 0; i < n; ++i) input.primitive_of.push_back(static_cast<int>(i % input.primitives));
    input.vectors = latent_segments(n, 13).cast<float>();
    input.durations.assign(static_cast<std::size_t>(n), 0.75);
    return input;
  });
  mv::PrimitiveSamplingOptions options;  // 200 samples, p = 2
  mv::perf::measure(state, [&] {
    const std::vector<mv::PrimitiveModule> modules =
        mv::build_primitive_modules(in.embedding, in.primitive_of, in.primitives, in.vectors, in.durations, options);
    benchmark::DoNotOptimize(modules.data());
  });
  state.counters["primitives"] = in.primitives;
}

// ---------------------------------------------------------------------------------------
// Synthesis from a vocabulary derived from a generated 30 Hz stream.

struct DerivedVocabulary {
  mv::Vocabulary vocabulary;
  int normalized_frames = 100;
};

DerivedVocabulary derive_from_generated(double seconds) {
  const mv::Motion motion = generated_motion(seconds, 30.0);
  const mv::ResolvedProfile profile = mv::resolve_profile(motion.skeleton, mv::io::builtin_profiles());
  const mv::SegmentOptions options;
  const mv::SessionSegmentation session =
      mv::segment_session(std::span<const mv::Motion>(&motion, 1), profile, options);
  mv::SegmentSet set;
  set.normalized_frames = options.normalized_frames;
  set.vectors = session.streams.at(0).normalized;
  for (const mv::Segment& s : session.streams.at(0).segments) {
    set.stream_of.push_back(0);
    set.durations_s.push_back(s.length() * motion.frame_time_s);
  }
  DerivedVocabulary out;
  out.vocabulary = mv::derive_vocabulary(set, mv::VocabularyOptions{});
  out.normalized_frames = set.normalized_frames;
  return out;
}

/// 500 frames at 30 Hz per iteration; the behavior cycles over all of them and the seed
/// changes, so the time averages over behaviors and draws (the sequence is fixed).
void BM_Synthesis(benchmark::State& state) {
  const DerivedVocabulary& derived = cached<DerivedVocabulary>(
      state.range(0), [&] { return derive_from_generated(static_cast<double>(state.range(0))); });
  const int behaviors = static_cast<int>(derived.vocabulary.behaviors.size());
  mv::SynthesisOptions options;
  options.frames = 500;
  options.fps = 30.0;
  std::int64_t iteration = 0;
  mv::perf::measure(state, [&] {
    options.behaviors = {static_cast<int>(iteration % behaviors)};
    options.seed = static_cast<std::uint64_t>(iteration++);
    const mv::Synthesis synthesis = mv::synthesize(derived.vocabulary, derived.normalized_frames, options);
    benchmark::DoNotOptimize(synthesis.frames.data());
  });
  state.counters["behaviors"] = behaviors;
  state.counters["primitives"] = static_cast<double>(derived.vocabulary.primitives.size());
}

// Quick size first, realistic size second (scripts/bench.sh picks by name).
BENCHMARK(BM_BvhParse)->ArgName("seconds")->Arg(10)->Arg(60)->Apply(mv::perf::configure)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ForwardKinematics)
    ->ArgName("seconds")
    ->Arg(10)
    ->Arg(60)
    ->Apply(mv::perf::configure)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Kcs)->ArgName("seconds")->Arg(10)->Arg(60)->Apply(mv::perf::configure)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SplineNormalisation)
    ->ArgName("seconds")
    ->Arg(10)
    ->Arg(60)
    ->Apply(mv::perf::configure)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Knn)->ArgName("N")->Arg(50)->Arg(200)->Apply(mv::perf::configure)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dijkstra)->ArgName("N")->Arg(200)->Arg(1000)->Apply(mv::perf::configure)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LanczosMds)->ArgName("N")->Arg(200)->Arg(1000)->Apply(mv::perf::configure)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepAndPrune)
    ->ArgName("N")
    ->Arg(1000)
    ->Arg(10000)
    ->Apply(mv::perf::configure)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShepardSampling)
    ->ArgName("N")
    ->Arg(100)
    ->Arg(1000)
    ->Apply(mv::perf::configure)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Synthesis)
    ->ArgName("seconds")
    ->Arg(60)
    ->Arg(120)
    ->Apply(mv::perf::configure)
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return mv::perf::run_main(argc, argv); }
