// Dijkstra against Floyd–Warshall (an independent all-pairs algorithm) on random graphs,
// the disconnected-graph status, symmetry, and thread-count independence.

#include "engine/manifold/geodesics.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <limits>
#include <random>

namespace mv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

NeighborhoodGraph random_graph(Eigen::Index n, int edges_per_vertex, unsigned seed, bool connect_chain) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Eigen::Index> vertex(0, n - 1);
  std::uniform_real_distribution<double> weight(0.1, 10.0);
  GraphEdges edges;
  for (Eigen::Index v = 0; v < n; ++v) {
    for (int e = 0; e < edges_per_vertex; ++e) {
      const Eigen::Index u = vertex(rng);
      if (u != v) edges.spatial.push_back({v, u, weight(rng)});
    }
    if (connect_chain && v + 1 < n) edges.spatial.push_back({v, v + 1, 5.0 + weight(rng)});
  }
  return build_neighborhood_graph(n, edges);
}

Eigen::MatrixXd floyd_warshall(const NeighborhoodGraph& g) {
  const Eigen::Index n = g.vertex_count();
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(n, n, kInf);
  for (Eigen::Index v = 0; v < n; ++v) {
    d(v, v) = 0;
    for (Eigen::Index e = g.row_offsets[v]; e < g.row_offsets[v + 1]; ++e) {
      d(v, g.columns[e]) = g.weights[e];
    }
  }
  for (Eigen::Index m = 0; m < n; ++m)
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) d(i, j) = std::min(d(i, j), d(i, m) + d(m, j));
  return d;
}

TEST(Geodesics, DijkstraAgreesWithFloydWarshall) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const NeighborhoodGraph g = random_graph(80 + 10 * seed, 2, seed, true);
    const GeodesicResult r = geodesic_distances(g);
    ASSERT_EQ(r.status, GeodesicStatus::ok) << r.message;
    const Eigen::MatrixXd expected = floyd_warshall(g);
    for (Eigen::Index i = 0; i < g.vertex_count(); ++i) {
      for (Eigen::Index j = 0; j < g.vertex_count(); ++j) {
        // float32 storage: the path length is rounded to float, and distances known from
        // earlier waves enter as floats too (2 waves here).
        EXPECT_NEAR(r.distances(i, j), expected(i, j), 2e-7 * expected(i, j));
        EXPECT_EQ(r.distances(i, j), r.distances(j, i));
      }
      EXPECT_EQ(r.distances(i, i), 0.0f);
    }
  }
}

TEST(Geodesics, WaveSizeChangesNothingBeyondRounding) {
  // One wave (no reuse of earlier rows) against waves of one source (maximal reuse: a
  // chain of up to 300 float roundings, each known distance seeding the next). The errors
  // do not pile up: a few float ulps.
  const NeighborhoodGraph g = random_graph(300, 2, 17, true);
  GeodesicOptions plain;
  plain.source_block = 1 << 20;
  GeodesicOptions reuse;
  reuse.source_block = 1;
  const GeodesicMatrix a = geodesic_distances(g, plain).distances;
  const GeodesicMatrix b = geodesic_distances(g, reuse).distances;
  EXPECT_LT(((a - b).cwiseAbs().array() / a.array().max(1e-30f)).maxCoeff(), 4e-7f);
  GeodesicOptions bad;
  bad.source_block = 0;
  EXPECT_EQ(bad.Validate(), "source_block = 0; violated: source_block >= 1");
}

TEST(Geodesics, SingleSourceMarksUnreachableVerticesInfinite) {
  GraphEdges edges;
  edges.spatial = {{0, 1, 1.0}, {1, 2, 2.0}, {3, 4, 1.0}};
  const NeighborhoodGraph g = build_neighborhood_graph(5, edges);
  std::vector<float> row(5);
  single_source_distances(g, 0, row.data());
  EXPECT_EQ(row, (std::vector<float>{0, 1, 3, INFINITY, INFINITY}));
}

TEST(Geodesics, DisconnectedGraphIsAStatusNamingTheComponents) {
  GraphEdges edges;
  edges.spatial = {{0, 1, 1.0}, {1, 2, 1.0}, {3, 4, 1.0}};
  const GeodesicResult r = geodesic_distances(build_neighborhood_graph(6, edges));
  EXPECT_EQ(r.status, GeodesicStatus::disconnected_graph);
  EXPECT_EQ(r.distances.size(), 0);
  EXPECT_EQ(r.components.count(), 3);
  EXPECT_NE(r.message.find("3 connected components (sizes 3, 2, 1)"), std::string::npos) << r.message;
}

TEST(Geodesics, IdenticalBytesForOneAndTwoThreads) {
  const NeighborhoodGraph g = random_graph(700, 3, 9, true);
  GeodesicMatrix one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = geodesic_distances(g).distances;
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = geodesic_distances(g).distances;
  }
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), sizeof(float) * one.size()), 0);
}

}  // namespace
}  // namespace mv
