// The incremental geodesic update against answers known by hand (a ring cut open, a ring
// edge lengthened) and against a full recompute on random graphs with removed, lengthened,
// shortened and added edges and appended vertices; identical bytes for one and two threads.

#include "engine/manifold/incremental.hpp"
#include "engine/manifold/blockwise_geodesics.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

namespace mv {
namespace {

/// A ring 0 … n−1 with unit edges, (n−1, 0) weighted `closing` (∞ = left out), plus
/// `extra` edges.
NeighborhoodGraph ring(Eigen::Index n, double closing, const std::vector<DirectedEdge>& extra, Eigen::Index vertices) {
  GraphEdges edges;
  for (Eigen::Index v = 0; v + 1 < n; ++v) edges.spatial.push_back({v, v + 1, 1.0});
  if (std::isfinite(closing)) edges.spatial.push_back({n - 1, 0, closing});
  edges.spatial.insert(edges.spatial.end(), extra.begin(), extra.end());
  return build_neighborhood_graph(vertices, edges);
}

/// Repairs every row unless `rerun_fraction` says otherwise (the designed graphs are small,
/// so most of their rows would lose more than the default quarter and be run again).
/// Never recomputes everything unless `recompute_fraction` says so.
GeodesicMatrix incremental(const NeighborhoodGraph& old_graph, const NeighborhoodGraph& new_graph,
                           IncrementalGeodesicResult* summary = nullptr,
                           double rerun_fraction = std::numeric_limits<double>::infinity(),
                           double recompute_fraction = std::numeric_limits<double>::infinity()) {
  const GeodesicResult old_exact = geodesic_distances(old_graph);
  MemoryGeodesicStore old_store(old_graph.vertex_count()), out(new_graph.vertex_count());
  old_store.write_rows(0, old_exact.distances);
  const IncrementalGeodesicResult result = incremental_geodesic_distances(
      old_graph, old_store, new_graph, out, GeodesicOptions{}, rerun_fraction, recompute_fraction);
  EXPECT_EQ(result.status, GeodesicStatus::ok) << result.message;
  if (summary != nullptr) *summary = result;
  return out.matrix();
}

TEST(IncrementalGeodesics, RingCutOpenWithANewDetourVertex) {
  // Old: a ring of 10. New: the edge (9, 0) removed, vertex 10 joined to 9 (weight 1) and
  // to 0 (weight 3), so going round the back now costs 4 instead of 1.
  const NeighborhoodGraph old_graph = ring(10, 1.0, {}, 10);
  const NeighborhoodGraph new_graph = ring(10, INFINITY, {{10, 9, 1.0}, {10, 0, 3.0}}, 11);
  IncrementalGeodesicResult summary;
  const GeodesicMatrix d = incremental(old_graph, new_graph, &summary);
  EXPECT_EQ(summary.raised_edges, 1);
  EXPECT_GT(summary.lost_entries, 0);
  for (Eigen::Index i = 0; i < 10; ++i) {
    for (Eigen::Index j = 0; j < 10; ++j) {
      const Eigen::Index lo = std::min(i, j), hi = std::max(i, j);
      EXPECT_EQ(d(i, j), static_cast<float>(std::min(hi - lo, lo + 4 + (9 - hi)))) << i << ", " << j;
    }
    EXPECT_EQ(d(i, 10), static_cast<float>(std::min(1 + (9 - i), 3 + i))) << i;
    EXPECT_EQ(d(10, i), d(i, 10));
  }
  EXPECT_EQ(d(10, 10), 0.0f);
}

TEST(IncrementalGeodesics, RingEdgeLengthened) {
  // The closing edge goes from 1 to 2.5; vertex 10 hangs off vertex 4 (weight 0.5).
  const NeighborhoodGraph old_graph = ring(10, 1.0, {}, 10);
  const NeighborhoodGraph new_graph = ring(10, 2.5, {{10, 4, 0.5}}, 11);
  IncrementalGeodesicResult summary;
  const GeodesicMatrix d = incremental(old_graph, new_graph, &summary);
  EXPECT_EQ(summary.raised_edges, 1);
  for (Eigen::Index i = 0; i < 10; ++i) {
    for (Eigen::Index j = 0; j < 10; ++j) {
      const Eigen::Index lo = std::min(i, j), hi = std::max(i, j);
      EXPECT_EQ(d(i, j), static_cast<float>(std::min<double>(hi - lo, lo + 2.5 + (9 - hi)))) << i << ", " << j;
    }
    EXPECT_EQ(d(i, 10), d(i, 4) + 0.5f) << i;
  }
}

/// Random connected graph on n_old vertices (a chain plus random edges), then its successor:
/// some old edges removed, lengthened or shortened, some old pairs joined, and n_new
/// vertices appended with edges to old and new ones. The chain stays, so both connect.
struct GraphPair {
  NeighborhoodGraph old_graph, new_graph;
};

GraphPair random_pair(Eigen::Index n_old, Eigen::Index n_new, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Eigen::Index> old_vertex(0, n_old - 1), new_vertex(n_old, n_old + n_new - 1);
  std::uniform_real_distribution<double> weight(0.5, 3.0), unit(0.0, 1.0);
  GraphEdges old_edges, new_edges;
  for (Eigen::Index v = 0; v + 1 < n_old; ++v) {
    const DirectedEdge chain{v, v + 1, 2.0 + weight(rng)};
    old_edges.spatial.push_back(chain);
    new_edges.spatial.push_back(chain);
  }
  for (Eigen::Index e = 0; e < 2 * n_old; ++e) {
    const Eigen::Index a = old_vertex(rng), b = old_vertex(rng);
    if (a == b) continue;
    const double w = weight(rng), fate = unit(rng);
    old_edges.spatial.push_back({a, b, w});
    if (fate < 0.15) continue;  // removed
    new_edges.spatial.push_back({a, b,
                                 fate < 0.3   ? 1.7 * w
                                 : fate < 0.4 ? 0.4 * w
                                              : w});  // lengthened, shortened, kept
  }
  for (Eigen::Index e = 0; e < n_old / 10; ++e) {  // new edges between old vertices
    const Eigen::Index a = old_vertex(rng), b = old_vertex(rng);
    if (a != b) new_edges.spatial.push_back({a, b, weight(rng)});
  }
  for (Eigen::Index x = n_old; x < n_old + n_new; ++x) {
    new_edges.spatial.push_back({x, old_vertex(rng), weight(rng)});
    new_edges.spatial.push_back({x, old_vertex(rng), 0.2 * weight(rng)});  // short cuts through x
    const Eigen::Index y = new_vertex(rng);
    if (y != x) new_edges.spatial.push_back({x, y, weight(rng)});
  }
  return {build_neighborhood_graph(n_old, old_edges), build_neighborhood_graph(n_old + n_new, new_edges)};
}

// Repaired rows, rows run again, and a mix of both all equal a full recompute (these graphs
// change so much that most rows lose over half their vertices: 0.6 mixes).
TEST(IncrementalGeodesics, RandomChangesEqualAFullRecompute) {
  for (const double rerun_fraction : {std::numeric_limits<double>::infinity(), 0.6, 0.0}) {
    Eigen::Index rerun = 0, repaired = 0;
    for (unsigned seed = 1; seed <= 6; ++seed) {
      const GraphPair pair = random_pair(200 + 20 * seed, 5 + seed, seed);
      IncrementalGeodesicResult summary;
      const GeodesicMatrix d = incremental(pair.old_graph, pair.new_graph, &summary, rerun_fraction);
      const GeodesicMatrix full = geodesic_distances(pair.new_graph).distances;
      EXPECT_GT(summary.raised_edges, 0) << seed;
      EXPECT_GT(summary.lowered_edges, 0) << seed;
      const Eigen::ArrayXXf relative = (d - full).array().abs() / full.array().max(1e-30f);
      EXPECT_LT(relative.maxCoeff(), 1e-6) << "seed " << seed << ", rerun fraction " << rerun_fraction;
      rerun += summary.rerun_sources;
      repaired += summary.recomputed_sources - summary.rerun_sources;
    }
    std::printf("[ incremental ] rerun fraction %g: %lld rows run again, %lld repaired\n", rerun_fraction,
                static_cast<long long>(rerun), static_cast<long long>(repaired));
    if (std::isinf(rerun_fraction)) {
      EXPECT_EQ(rerun, 0);
    }
    if (rerun_fraction == 0) {
      EXPECT_EQ(repaired, 0);
    }
    if (rerun_fraction == 0.6) {
      EXPECT_GT(rerun, 0);
      EXPECT_GT(repaired, 0);
    }
  }
}

/// The in-place form on the same pair: the whole matrix read back through the store.
GeodesicMatrix in_place(const NeighborhoodGraph& old_graph, const NeighborhoodGraph& new_graph,
                        IncrementalGeodesicResult& summary, double rerun_fraction,
                        double recompute_fraction = std::numeric_limits<double>::infinity()) {
  AppendedGeodesicStore store(geodesic_distances(old_graph).distances);
  summary =
      update_geodesics_in_place(old_graph, new_graph, store, GeodesicOptions{}, rerun_fraction, recompute_fraction);
  EXPECT_EQ(summary.status, GeodesicStatus::ok) << summary.message;
  EXPECT_EQ(store.points(), new_graph.vertex_count());
  GeodesicMatrix whole(store.points(), store.points());
  store.read_block(0, 0, whole);
  // A block across the old/new corner reads the same entries.
  const Eigen::Index n_old = old_graph.vertex_count();
  GeodesicMatrix corner(6, 9);
  store.read_block(n_old - 3, n_old - 5, corner);
  EXPECT_EQ(corner, whole.block(n_old - 3, n_old - 5, 6, 9));
  if (summary.recomputed_all) return whole;
  // An update needs a store with nothing appended yet.
  EXPECT_THROW(update_geodesics_in_place(old_graph, new_graph, store), std::invalid_argument);
  return whole;
}

bool same_bytes(const GeodesicMatrix& a, const GeodesicMatrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<size_t>(a.size())) == 0;
}

/// The in-place form's counts are the store form's.
void expect_same_counts(const IncrementalGeodesicResult& placed, const IncrementalGeodesicResult& stored) {
  EXPECT_EQ(placed.recomputed_sources, stored.recomputed_sources);
  EXPECT_EQ(placed.rerun_sources, stored.rerun_sources);
  EXPECT_EQ(placed.lost_entries, stored.lost_entries);
  EXPECT_EQ(placed.shortened_entries, stored.shortened_entries);
  EXPECT_GT(placed.shortened_entries, 0);
}

// The old rows updated where they lie and the new rows appended give the bytes and the
// counts of the store form, for repaired rows, rows run again and a mix.
TEST(IncrementalGeodesics, InPlaceGivesTheStoreFormsBytes) {
  for (const double rerun_fraction : {std::numeric_limits<double>::infinity(), 0.6, 0.0}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const GraphPair pair = random_pair(180 + 20 * seed, 4 + seed, 30 + seed);
      IncrementalGeodesicResult stored, placed;
      const GeodesicMatrix a = incremental(pair.old_graph, pair.new_graph, &stored, rerun_fraction);
      const GeodesicMatrix b = in_place(pair.old_graph, pair.new_graph, placed, rerun_fraction);
      EXPECT_TRUE(same_bytes(a, b)) << "seed " << seed << ", rerun fraction " << rerun_fraction;
      expect_same_counts(placed, stored);
    }
  }
}

// When most sampled rows would run again, every row is computed afresh: the result is then
// a full recompute's, byte for byte (in memory: geodesic_distances; through stores: the
// blockwise waves), and the sample says why.
TEST(IncrementalGeodesics, MostRowsRunningAgainRecomputesThemAll) {
  const GraphPair pair = random_pair(400, 10, 41);
  IncrementalGeodesicResult stored, placed;
  const GeodesicMatrix a = incremental(pair.old_graph, pair.new_graph, &stored, 0.0, kDefaultRecomputeFraction);
  const GeodesicMatrix b = in_place(pair.old_graph, pair.new_graph, placed, 0.0, kDefaultRecomputeFraction);
  for (const IncrementalGeodesicResult* r : {&stored, &placed}) {
    EXPECT_TRUE(r->recomputed_all);
    EXPECT_EQ(r->sampled_sources, 16);
    EXPECT_GT(2 * r->sampled_reruns, r->sampled_sources);
    EXPECT_EQ(r->rerun_sources, 400);
  }
  EXPECT_TRUE(same_bytes(b, geodesic_distances(pair.new_graph).distances));
  MemoryGeodesicStore blockwise(pair.new_graph.vertex_count());
  ASSERT_EQ(blockwise_geodesic_distances(pair.new_graph, blockwise).status, GeodesicStatus::ok);
  EXPECT_TRUE(same_bytes(a, blockwise.matrix()));
  // Rows that are only ever repaired never trigger it; in place, the sampled rows' updates
  // stand, and the result and counts are the store form's all the same.
  IncrementalGeodesicResult repaired, repaired_in_place;
  const double never = std::numeric_limits<double>::infinity();
  const GeodesicMatrix c = incremental(pair.old_graph, pair.new_graph, &repaired, never, kDefaultRecomputeFraction);
  const GeodesicMatrix d =
      in_place(pair.old_graph, pair.new_graph, repaired_in_place, never, kDefaultRecomputeFraction);
  EXPECT_FALSE(repaired.recomputed_all);
  EXPECT_EQ(repaired.sampled_reruns, 0);
  EXPECT_EQ(repaired.sampled_sources, 16);
  EXPECT_TRUE(same_bytes(c, d));
  expect_same_counts(repaired_in_place, repaired);
}

TEST(IncrementalGeodesics, IdenticalBytesForOneAndTwoThreads) {
  const GraphPair pair = random_pair(400, 12, 21);
  GeodesicMatrix one, two;
  {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    one = incremental(pair.old_graph, pair.new_graph);
  }
  {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    two = incremental(pair.old_graph, pair.new_graph);
  }
  EXPECT_TRUE(same_bytes(one, two));
}

}  // namespace
}  // namespace mv
