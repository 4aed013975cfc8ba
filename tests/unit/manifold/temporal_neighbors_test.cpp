// WTN and CTN on designed sequences whose pairs and components are known by hand.

#include "engine/manifold/temporal_neighbors.hpp"

#include <gtest/gtest.h>

#include "engine/manifold/neighbors.hpp"

namespace mv {
namespace {

using Pairs = std::vector<std::pair<Eigen::Index, Eigen::Index>>;

/// Neighbourhoods written out by hand (distances 1 + index, irrelevant to CTN).
Neighborhoods hand_neighborhoods(const std::vector<std::vector<Eigen::Index>>& lists) {
  Neighborhoods nb;
  nb.offsets = {0};
  for (const auto& list : lists) {
    for (const Eigen::Index j : list) {
      nb.indices.push_back(j);
      nb.distances.push_back(1.0 + static_cast<double>(j));
    }
    nb.offsets.push_back(static_cast<Eigen::Index>(nb.indices.size()));
  }
  return nb;
}

/// Two traversals of a line, A = points 0..4 at (x, 0) and B = points 5..9 at (x, 0.1).
PointMatrix two_traversals() {
  PointMatrix p(10, 2);
  for (int i = 0; i < 5; ++i) {
    p.row(i) << i, 0.0;
    p.row(i + 5) << i, 0.1;
  }
  return p;
}

TEST(CommonTemporalNeighbors, DesignedTraversalsGiveTheHandComputedPairs) {
  // With k = 1 and trivial window 1, every point's only neighbour is its twin on the other
  // traversal (i ↔ i ± 5): the window removes i ± 1, and 4/5 are excluded from each other
  // because they are adjacent in one sequence.
  const PointMatrix p = two_traversals();
  const SequenceLayout layout(10);
  NeighborhoodOptions options;
  options.k = 1;
  options.trivial_window = 1;
  const Neighborhoods nb = find_neighborhoods(p, layout, options);
  for (Eigen::Index i = 0; i < 10; ++i) EXPECT_EQ(nb.neighbors_of(i)[0], i < 5 ? i + 5 : i - 5);
  // x = 4 fails (its twin 9 has no successor); x = 9 has no successor.
  const Pairs expected{{0, 5}, {1, 6}, {2, 7}, {3, 8}, {5, 0}, {6, 1}, {7, 2}, {8, 3}};
  EXPECT_EQ(common_temporal_neighbors(nb, layout), expected);
  const Components c = link_components(10, expected);
  EXPECT_EQ(c.component_of, (std::vector<Eigen::Index>{0, 1, 2, 3, 4, 0, 1, 2, 3, 5}));
  EXPECT_EQ(c.sizes, (std::vector<Eigen::Index>{2, 2, 2, 2, 1, 1}));
  EXPECT_EQ(c.non_singleton_count(), 4);
  // CTN edges: the twin distance 0.1 divided by c_ctn.
  TemporalNeighborOptions t;
  t.c_ctn = 100;
  const auto edges = common_temporal_edges(nb, expected, t);
  ASSERT_EQ(edges.size(), expected.size());
  for (const DirectedEdge& e : edges) EXPECT_NEAR(e.weight, 0.001, 1e-15);
}

TEST(CommonTemporalNeighbors, NeverPairAcrossASequenceBreak) {
  // nbhd(2) = {0}, nbhd(3) = {1}: (2, 0) is a CTN pair only if 3 follows 2 in time.
  const Neighborhoods nb = hand_neighborhoods({{4}, {5}, {0}, {1}, {0}, {1}});
  EXPECT_EQ(common_temporal_neighbors(nb, SequenceLayout(6)), (Pairs{{0, 4}, {2, 0}, {4, 0}}));
  // Break at 3: x = 2 has no successor any more.
  EXPECT_EQ(common_temporal_neighbors(nb, SequenceLayout(6, {3})), (Pairs{{0, 4}, {4, 0}}));
  // Break at 5: y = 4 has no successor, so (0, 4) goes; (4, 0) needs 5 to follow 4.
  EXPECT_EQ(common_temporal_neighbors(nb, SequenceLayout(6, {5})), (Pairs{{2, 0}}));
}

TEST(CommonTemporalNeighbors, ComponentsJoinChainsOfPairs) {
  const Components c = link_components(9, {{0, 2}, {5, 2}, {8, 7}});
  EXPECT_EQ(c.component_of, (std::vector<Eigen::Index>{0, 1, 0, 2, 3, 0, 4, 5, 5}));
  EXPECT_EQ(c.sizes, (std::vector<Eigen::Index>{3, 1, 1, 1, 1, 2}));
  EXPECT_EQ(c.non_singleton_count(), 2);
  EXPECT_THROW(link_components(3, {{0, 3}}), std::invalid_argument);
}

TEST(WeightedTemporalNeighbors, DivideByCatnOrKeepTheDistanceAndStopAtBreaks) {
  PointMatrix p(5, 1);
  p << 0, 2, 5, 9, 14;
  const SequenceLayout layout(5, {3});
  TemporalNeighborOptions t;
  t.c_atn = 2;
  auto edges = weighted_temporal_edges(p, layout, t);
  ASSERT_EQ(edges.size(), 3u);  // 0-1, 1-2, 3-4; not 2-3
  EXPECT_EQ(edges[0].from, 0);
  EXPECT_EQ(edges[0].to, 1);
  EXPECT_DOUBLE_EQ(edges[0].weight, 1.0);
  EXPECT_DOUBLE_EQ(edges[1].weight, 1.5);
  EXPECT_EQ(edges[2].from, 3);
  EXPECT_DOUBLE_EQ(edges[2].weight, 2.5);
  t.c_atn = -1;  // the paper's flag: keep the spatial distance
  edges = weighted_temporal_edges(p, layout, t);
  EXPECT_DOUBLE_EQ(edges[0].weight, 2.0);
  EXPECT_DOUBLE_EQ(edges[2].weight, 5.0);
}

TEST(TemporalNeighborOptions, ValidateNamesTheViolatedCondition) {
  TemporalNeighborOptions t;
  EXPECT_EQ(t.Validate(), "");
  t.c_atn = 0;
  EXPECT_EQ(t.Validate(), "c_atn = 0; violated: c_atn != 0 and finite (negative keeps the spatial distance)");
  t = {};
  t.c_ctn = 0.5;
  EXPECT_EQ(t.Validate(), "c_ctn = 0.5; violated: 1 <= c_ctn < inf");
}

}  // namespace
}  // namespace mv
