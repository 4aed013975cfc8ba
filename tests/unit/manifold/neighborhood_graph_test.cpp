// The symmetric CSR graph: the rules for combining spatial, WTN and CTN edges, symmetry by
// elementwise minimum, joining links and components.

#include "engine/manifold/neighborhood_graph.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_symmetric_and_sorted(const NeighborhoodGraph& g) {
  for (Eigen::Index v = 0; v < g.vertex_count(); ++v) {
    for (Eigen::Index e = g.row_offsets[v]; e < g.row_offsets[v + 1]; ++e) {
      const Eigen::Index u = g.columns[e];
      EXPECT_NE(u, v);
      if (e > g.row_offsets[v]) {
        EXPECT_LT(g.columns[e - 1], u);
      }
      EXPECT_EQ(g.weight(u, v), g.weights[e]);
    }
  }
}

TEST(NeighborhoodGraph, SymmetrisesByTheElementwiseMinimum) {
  GraphEdges edges;
  edges.spatial = {{0, 1, 3.0}, {1, 0, 2.0}, {1, 2, 5.0}, {3, 2, 1.0}};
  const NeighborhoodGraph g = build_neighborhood_graph(4, edges);
  expect_symmetric_and_sorted(g);
  EXPECT_EQ(g.edge_count(), 3);
  EXPECT_EQ(g.weight(0, 1), 2.0);
  EXPECT_EQ(g.weight(2, 1), 5.0);  // one direction only: kept
  EXPECT_EQ(g.weight(2, 3), 1.0);
  EXPECT_EQ(g.weight(0, 3), kInf);
}

TEST(NeighborhoodGraph, TemporalEdgesReplaceAndCommonEdgesLower) {
  GraphEdges edges;
  edges.spatial = {{0, 1, 1.0}, {1, 0, 1.0}, {0, 2, 4.0}, {2, 0, 4.0}};
  // WTN 0↔1 at 3.0 replaces the spatial 1.0 (c_atn < 1 lengthens), in both directions.
  edges.temporal = {{0, 1, 3.0}, {1, 2, 0.5}};
  // CTN 0→2 lowers 4.0 to 0.04; CTN 1→0 at 5.0 does not raise the WTN weight 3.0.
  edges.common = {{0, 2, 0.04}, {1, 0, 5.0}};
  const NeighborhoodGraph g = build_neighborhood_graph(3, edges);
  expect_symmetric_and_sorted(g);
  EXPECT_EQ(g.weight(0, 1), 3.0);
  EXPECT_EQ(g.weight(1, 2), 0.5);
  EXPECT_EQ(g.weight(2, 0), 0.04);  // 2→0 stays 4.0; the minimum of the two directions wins
}

TEST(NeighborhoodGraph, RejectsBadEdges) {
  GraphEdges edges;
  edges.spatial = {{0, 0, 1.0}};
  EXPECT_THROW(build_neighborhood_graph(2, edges), std::invalid_argument);
  edges.spatial = {{0, 2, 1.0}};
  EXPECT_THROW(build_neighborhood_graph(2, edges), std::invalid_argument);
  edges.spatial = {{0, 1, -1.0}};
  EXPECT_THROW(build_neighborhood_graph(2, edges), std::invalid_argument);
  edges.spatial = {{0, 1, std::nan("")}};
  EXPECT_THROW(build_neighborhood_graph(2, edges), std::invalid_argument);
}

TEST(NeighborhoodGraph, KnnGraphOfRandomPointsIsSymmetricWithMinWeights) {
  const PointMatrix p = test::random_points(200, 4, 11);
  NeighborhoodOptions o;
  o.k = 5;
  const Neighborhoods nb = find_neighborhoods(p, SequenceLayout(200), o);
  GraphEdges edges;
  edges.spatial = spatial_edges(nb);
  const NeighborhoodGraph g = build_neighborhood_graph(200, edges);
  expect_symmetric_and_sorted(g);
  // Every kNN relation is an edge weighted by the distance (the same either way).
  Eigen::Index mutual = 0;
  for (Eigen::Index i = 0; i < 200; ++i) {
    const auto nbrs = nb.neighbors_of(i);
    for (size_t m = 0; m < nbrs.size(); ++m) {
      EXPECT_EQ(g.weight(i, nbrs[m]), nb.distances_of(i)[m]);
      const auto back = nb.neighbors_of(nbrs[m]);
      mutual += std::find(back.begin(), back.end(), i) != back.end();
    }
  }
  EXPECT_EQ(g.edge_count(), 200 * 5 - mutual / 2);
}

TEST(NeighborhoodGraph, ComponentsAndJoiningLinks) {
  GraphEdges edges;
  edges.spatial = {{0, 1, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}};
  NeighborhoodGraph g = build_neighborhood_graph(6, edges);
  Components c = graph_components(g);
  EXPECT_EQ(c.count(), 3);
  EXPECT_EQ(c.sizes, (std::vector<Eigen::Index>{2, 3, 1}));
  const std::vector<PointLink> links{{1, 2, 7.0}, {5, 4, 2.0}, {0, 1, 0.5}};
  g = add_links(g, links);
  expect_symmetric_and_sorted(g);
  EXPECT_EQ(g.weight(1, 2), 7.0);
  EXPECT_EQ(g.weight(4, 5), 2.0);
  EXPECT_EQ(g.weight(0, 1), 0.5);  // the smaller weight is kept
  EXPECT_EQ(graph_components(g).count(), 1);
}

}  // namespace
}  // namespace mv
