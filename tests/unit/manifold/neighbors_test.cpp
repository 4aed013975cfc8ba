// Neighbourhoods against brute force in plain double loops (an independent oracle), on
// random data, data with exact ties, large offsets, trivial windows and sequence breaks.

#include "engine/manifold/neighbors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

void expect_knn_matches_brute_force(const PointMatrix& p, const SequenceLayout& layout, int k, int window) {
  NeighborhoodOptions options;
  options.k = k;
  options.trivial_window = window;
  const Neighborhoods nb = find_neighborhoods(p, layout, options);
  ASSERT_EQ(nb.point_count(), p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const auto expected = test::brute_sorted(p, layout, i, window);
    const auto got = nb.neighbors_of(i);
    const auto dist = nb.distances_of(i);
    ASSERT_EQ(got.size(), static_cast<size_t>(k));
    for (int m = 0; m < k; ++m) {
      ASSERT_EQ(got[m], expected[m].second) << "point " << i << " rank " << m;
      ASSERT_NEAR(dist[m], expected[m].first, 1e-12 * (1 + expected[m].first));
    }
  }
}

TEST(KNearest, MatchesBruteForceOnRandomPointsAcrossTiles) {
  const PointMatrix p = test::random_points(600, 3, 1);  // 600 > 2 tiles of 256
  const SequenceLayout layout(p.rows());
  for (int k : {1, 5, 12}) expect_knn_matches_brute_force(p, layout, k, 0);
}

TEST(KNearest, MatchesBruteForceInHighDimensionWithLargeOffset) {
  // A common offset of 1e4 would wreck ‖x‖² + ‖y‖² − 2xᵀy in float without centring.
  PointMatrix p = test::random_points(400, 120, 2, 0.01);
  p.array() += 1e4;
  expect_knn_matches_brute_force(p, SequenceLayout(p.rows()), 8, 0);
}

TEST(KNearest, BreaksExactTiesByIndex) {
  // Integer grid: many exactly equal distances; plus exact duplicates (distance 0).
  PointMatrix p(6 * 6 * 6 + 10, 3);
  Eigen::Index r = 0;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 6; ++z) p.row(r++) << x, y, z;
  for (int d = 0; d < 10; ++d) p.row(r++) = p.row(17 * d);
  const SequenceLayout layout(p.rows());
  expect_knn_matches_brute_force(p, layout, 6, 0);
  // The grid point (1,1,1) (row 43) has six neighbours at distance 1: the face neighbours
  // in index order, which are 7, 37, 42, 44, 49, 79.
  NeighborhoodOptions options;
  options.k = 6;
  const Neighborhoods nb = find_neighborhoods(p, layout, options);
  const auto got = nb.neighbors_of(43);
  EXPECT_EQ(std::vector<Eigen::Index>(got.begin(), got.end()), (std::vector<Eigen::Index>{7, 37, 42, 44, 49, 79}));
  // A duplicate's nearest neighbour is its twin at distance 0.
  EXPECT_EQ(nb.neighbors_of(216)[0], 0);
  EXPECT_EQ(nb.distances_of(216)[0], 0.0);
}

TEST(KNearest, TrivialWindowExcludesTemporalNeighboursButNotAcrossBreaks) {
  // A slow random walk: without the window every point's neighbours are its own frames.
  PointMatrix p(300, 4);
  std::mt19937 rng(3);
  std::normal_distribution<double> step(0.0, 0.01);
  p.row(0).setZero();
  for (Eigen::Index i = 1; i < p.rows(); ++i) {
    for (int c = 0; c < 4; ++c) p(i, c) = p(i - 1, c) + step(rng);
  }
  const SequenceLayout layout(p.rows(), {100, 200});
  expect_knn_matches_brute_force(p, layout, 6, 5);
  NeighborhoodOptions options;
  options.k = 6;
  options.trivial_window = 5;
  const Neighborhoods nb = find_neighborhoods(p, layout, options);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (const Eigen::Index j : nb.neighbors_of(i)) {
      if (layout.sequence_of(i) == layout.sequence_of(j)) {
        EXPECT_GT(std::abs(i - j), 5);
      }
    }
  }
  // Point 99 ends the first sequence and 100 starts the next: the window does not span the
  // break, so 100 may (and for this walk, being its spatial successor, does) neighbour 99.
  const auto of99 = nb.neighbors_of(99);
  EXPECT_NE(std::find(of99.begin(), of99.end(), 100), of99.end());
}

TEST(KNearest, RejectsTooFewAdmissiblePoints) {
  const PointMatrix p = test::random_points(10, 2, 4);
  NeighborhoodOptions options;
  options.k = 6;
  options.trivial_window = 2;  // 10 − 5 = 5 admissible points for a middle point
  EXPECT_THROW(find_neighborhoods(p, SequenceLayout(10), options), std::invalid_argument);
  options.k = 5;
  EXPECT_NO_THROW(find_neighborhoods(p, SequenceLayout(10), options));
}

TEST(EpsilonBall, MatchesBruteForce) {
  const PointMatrix p = test::random_points(500, 5, 5);
  const SequenceLayout layout(p.rows(), {250});
  NeighborhoodOptions options;
  options.type = NeighborhoodType::epsilon_ball;
  options.epsilon = 1.0;
  options.trivial_window = 2;
  const Neighborhoods nb = find_neighborhoods(p, layout, options);
  Eigen::Index total = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    auto expected = test::brute_sorted(p, layout, i, 2);
    std::erase_if(expected, [](const auto& e) { return e.first > 1.0; });
    const auto got = nb.neighbors_of(i);
    ASSERT_EQ(got.size(), expected.size()) << "point " << i;
    for (size_t m = 0; m < got.size(); ++m) EXPECT_EQ(got[m], expected[m].second);
    total += static_cast<Eigen::Index>(got.size());
  }
  EXPECT_GT(total, 1000);  // the test means something
}

TEST(NeighborhoodOptions, ValidateNamesTheViolatedCondition) {
  NeighborhoodOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.k = 0;
  EXPECT_EQ(o.Validate(), "k = 0; violated: k >= 1");
  o = {};
  o.type = NeighborhoodType::epsilon_ball;
  EXPECT_EQ(o.Validate(), "epsilon = 0; violated: 0 < epsilon < inf");
  o = {};
  o.trivial_window = -1;
  EXPECT_EQ(o.Validate(), "trivial_window = -1; violated: trivial_window >= 0");
  for (auto t : {NeighborhoodType::k_nearest, NeighborhoodType::epsilon_ball}) {
    EXPECT_EQ(neighborhood_type_from_string(to_string(t)), t);
  }
  for (auto m : {DistanceMetric::euclidean, DistanceMetric::phase_space}) {
    EXPECT_EQ(distance_metric_from_string(to_string(m)), m);
  }
  EXPECT_FALSE(neighborhood_type_from_string("knn").has_value());
}

TEST(PhaseSpace, ConcatenatesCentralDifferencesWithinSequences) {
  PointMatrix p(6, 1);
  p << 0, 1, 3, 6, 10, 20;
  const SequenceLayout layout(6, {4});  // sequences [0, 4) and [4, 6)
  const PointMatrix q = phase_space_points(p, layout, 2.0);
  ASSERT_EQ(q.cols(), 2);
  EXPECT_EQ(q.col(0), p.col(0));
  // Velocities: forward 1, central 1.5, 2.5, backward 3 | forward 10, backward 10; ×2.
  Eigen::VectorXd v(6);
  v << 2, 3, 5, 6, 20, 20;
  EXPECT_EQ(q.col(1), v);
  // A sequence of one point has velocity 0.
  const PointMatrix single = phase_space_points(p, SequenceLayout(6, {5}), 1.0);
  EXPECT_EQ(single(5, 1), 0.0);
}

TEST(ComponentLinks, FindTheShortestLinkOfEveryPairOfComponents) {
  // Three clouds; brute force over all cross pairs.
  PointMatrix p = test::random_points(300, 6, 6);
  std::vector<Eigen::Index> component(300);
  for (Eigen::Index i = 0; i < 300; ++i) {
    component[static_cast<size_t>(i)] = i % 3;
    p.row(i).array() += 4.0 * static_cast<double>(i % 3);
  }
  const auto links = shortest_component_links(p, component, 3);
  ASSERT_EQ(links.size(), 3u);
  size_t at = 0;
  for (Eigen::Index a = 0; a < 3; ++a) {
    for (Eigen::Index b = a + 1; b < 3; ++b) {
      std::tuple<double, Eigen::Index, Eigen::Index> best{1e300, -1, -1};
      for (Eigen::Index i = 0; i < 300; ++i) {
        for (Eigen::Index j = i + 1; j < 300; ++j) {
          const Eigen::Index ci = component[static_cast<size_t>(i)];
          const Eigen::Index cj = component[static_cast<size_t>(j)];
          if (std::min(ci, cj) != a || std::max(ci, cj) != b) continue;
          best = std::min(best, std::tuple{test::brute_distance(p, i, j), i, j});
        }
      }
      EXPECT_EQ(links[at].a, std::get<1>(best));
      EXPECT_EQ(links[at].b, std::get<2>(best));
      EXPECT_NEAR(links[at].distance, std::get<0>(best), 1e-12);
      ++at;
    }
  }
}

}  // namespace
}  // namespace mv
