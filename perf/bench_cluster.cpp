// Sweep-and-prune on clustered Gaussian blobs in 3-D, N = 1e3, 1e4, 1e5 points, at the
// primitives' default separation (0.02 x RMS radius) and at a 2.5x larger one (the behaviors'
// 0.05). The generator is portable: mt19937_64 output turned into normals by Box-Muller here,
// because std::normal_distribution differs between standard libraries.
//
//   build-*/perf/bench_cluster [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "engine/cluster/sweep_and_prune.hpp"

namespace {

// Uniform in (0, 1]: never 0, so log() below is finite.
double uniform_open(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53; }

// 40 blobs with centres uniform in [0, 10]^3 and spreads 0.1 .. 0.5; each point picks a blob.
Eigen::MatrixXd gaussian_blobs(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  constexpr int kBlobs = 40;
  Eigen::MatrixXd centres(kBlobs, 3);
  Eigen::VectorXd spread(kBlobs);
  for (int b = 0; b < kBlobs; ++b) {
    for (int d = 0; d < 3; ++d) centres(b, d) = 10.0 * uniform_open(rng);
    spread(b) = 0.1 + 0.4 * uniform_open(rng);
  }
  Eigen::MatrixXd points(n, 3);
  for (int i = 0; i < n; ++i) {
    const int b = static_cast<int>(rng() % kBlobs);
    for (int d = 0; d < 3; ++d) {
      const double radius = std::sqrt(-2.0 * std::log(uniform_open(rng)));
      const double normal = radius * std::cos(2.0 * std::numbers::pi * uniform_open(rng));
      points(i, d) = centres(b, d) + spread(b) * normal;
    }
  }
  return points;
}

void BM_SweepAndPrune(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd points = gaussian_blobs(n, 2024);
  mv::SweepAndPruneOptions options;
  options.relative_separation = static_cast<double>(state.range(1)) / 1000.0;
  mv::Clustering clustering;
  for (auto _ : state) {
    clustering = mv::cluster_sweep_and_prune(points, options);
    benchmark::DoNotOptimize(clustering.label.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["clusters"] = clustering.cluster_count;
  state.counters["singletons"] = clustering.singleton_count();
  state.counters["candidate_pairs"] = static_cast<double>(clustering.candidate_pairs);
  state.counters["overlapping_pairs"] = static_cast<double>(clustering.overlapping_pairs);
}

// Arguments: N, relative separation in thousandths.
BENCHMARK(BM_SweepAndPrune)
    ->ArgsProduct({{1000, 10000, 100000}, {20, 50}})
    ->ArgNames({"N", "sep_permille"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
