// Kernels of engine/manifold at the paper's segment size (100 frames × 27 DOFs = 2700-D):
// exact kNN (projected candidates, and float tiles over all pairs), all-sources Dijkstra, Lanczos MDS, at N = 1000,
// 2000, 4000. Inputs are smooth functions of three latent parameters, like
// perf/peers/sklearn_isomap.py generates (a connected k = 8 graph).
//   build/perf/bench_manifold --benchmark_filter=Knn

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <random>

#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/internal/gram_kernel.hpp"
#include "engine/manifold/internal/neighbor_search.hpp"
#include "engine/manifold/mds.hpp"
#include "engine/manifold/neighborhood_graph.hpp"
#include "engine/manifold/neighbors.hpp"

namespace {

constexpr int kFrames = 100;
constexpr int kDofs = 27;

mv::PointMatrix segments(Eigen::Index n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd w(9, kDofs);
  for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = normal(rng);
  Eigen::VectorXd freq(kDofs), phase0(kDofs);
  for (int j = 0; j < kDofs; ++j) {
    freq[j] = 0.5 + 1.5 * uniform(rng);
    phase0[j] = 2 * std::numbers::pi * uniform(rng);
  }
  mv::PointMatrix p(n, kFrames * kDofs);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d z(uniform(rng), uniform(rng), uniform(rng));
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

/// Inputs are built once per size and shared by the benchmarks.
struct Fixture {
  mv::PointMatrix points;
  mv::NeighborhoodGraph graph;
  mv::GeodesicMatrix geodesics;
};

const Fixture& fixture(Eigen::Index n) {
  static std::map<Eigen::Index, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[n];
  if (!slot) {
    slot = std::make_unique<Fixture>();
    slot->points = segments(n, 7);
    const mv::Neighborhoods nb = mv::find_neighborhoods(slot->points, mv::SequenceLayout(n), mv::NeighborhoodOptions{});
    mv::GraphEdges edges;
    edges.spatial = mv::spatial_edges(nb);
    slot->graph = mv::build_neighborhood_graph(n, edges);
  }
  return *slot;
}

void BM_Knn(benchmark::State& state) {
  const Fixture& f = fixture(state.range(0));
  for (auto _ : state) {
    const mv::Neighborhoods nb = mv::find_neighborhoods(f.points, mv::SequenceLayout(f.points.rows()), {});
    benchmark::DoNotOptimize(nb.indices.data());
  }
}

/// The same neighbourhoods from float Gram tiles over all pairs (the projected search's
/// fallback, and the method before it), measured beside BM_Knn.
void BM_KnnAllPairs(benchmark::State& state) {
  const Fixture& f = fixture(state.range(0));
  for (auto _ : state) {
    const mv::Neighborhoods nb = mv::internal::find_neighborhoods(f.points, mv::SequenceLayout(f.points.rows()), {},
                                                                  mv::internal::CandidateSearch::all_pairs);
    benchmark::DoNotOptimize(nb.indices.data());
  }
  // Gram work done: the upper block triangle, N²/2 pairs × 2·D flops.
  const double n = double(state.range(0));
  state.counters["gram_flops"] =
      benchmark::Counter(n * n * 2700.0 * double(state.iterations()), benchmark::Counter::kIsRate);
}

/// The float Gram kernel alone: one 256 × 256 tile at depth 2700 (single thread).
void BM_GramTile(benchmark::State& state) {
  const Eigen::Index rows = 256 + mv::internal::kRowPadding, stride = 2704;
  std::vector<float> a(static_cast<size_t>(rows * stride), 0.0f);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  for (Eigen::Index i = 0; i < 256; ++i)
    for (Eigen::Index k = 0; k < 2700; ++k) a[static_cast<size_t>(i * stride + k)] = uniform(rng);
  std::vector<float> g(260 * 260);
  for (auto _ : state) {
    mv::internal::gram_tile(a.data(), 256, a.data(), 256, 2700, stride, g.data(), 260);
    benchmark::DoNotOptimize(g.data());
  }
  state.SetLabel(mv::internal::gram_kernel_name());
  state.counters["flops"] =
      benchmark::Counter(2.0 * 256 * 256 * 2700 * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Dijkstra(benchmark::State& state) {
  const Fixture& f = fixture(state.range(0));
  for (auto _ : state) {
    mv::GeodesicOptions options;
    if (state.range(1) > 0) options.source_block = int(state.range(1));
    mv::GeodesicResult g = mv::geodesic_distances(f.graph, options);
    if (g.status != mv::GeodesicStatus::ok) state.SkipWithError(g.message.c_str());
    benchmark::DoNotOptimize(g.distances.data());
  }
  state.counters["edges"] = double(f.graph.edge_count());
}

void BM_LanczosMds(benchmark::State& state) {
  Fixture& f = const_cast<Fixture&>(fixture(state.range(0)));
  if (f.geodesics.size() == 0) f.geodesics = mv::geodesic_distances(f.graph).distances;
  Eigen::Index products = 0;
  for (auto _ : state) {
    const mv::MdsResult r = mv::classical_mds(f.geodesics, {});
    products = r.summary.matrix_vector_products;
    benchmark::DoNotOptimize(r.embedding.data());
  }
  state.counters["products"] = double(products);
}

}  // namespace

BENCHMARK(BM_Knn)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_KnnAllPairs)->Arg(4000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GramTile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dijkstra)
    ->Args({1000, 0})
    ->Args({2000, 0})
    ->Args({4000, 0})
    ->Args({2000, 1 << 30})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_LanczosMds)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
