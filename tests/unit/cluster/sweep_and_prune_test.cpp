#include "engine/cluster/sweep_and_prune.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace mv {
namespace {

// Independent oracle: every pair, Chebyshev distance < sep, components by flood fill,
// numbered in order of first appearance.
struct BruteForce {
  std::vector<int> label;
  std::int64_t edges = 0;
};

BruteForce brute_force(const Eigen::MatrixXd& points, double sep) {
  const int n = static_cast<int>(points.rows());
  std::vector<std::vector<int>> adjacent(n);
  BruteForce result;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double chebyshev = (points.row(i) - points.row(j)).cwiseAbs().maxCoeff();
      if (chebyshev < sep) {
        adjacent[i].push_back(j);
        adjacent[j].push_back(i);
        ++result.edges;
      }
    }
  }
  result.label.assign(n, -1);
  int next = 0;
  for (int start = 0; start < n; ++start) {
    if (result.label[start] >= 0) continue;
    std::vector<int> stack = {start};
    result.label[start] = next;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (int j : adjacent[i]) {
        if (result.label[j] < 0) {
          result.label[j] = next;
          stack.push_back(j);
        }
      }
    }
    ++next;
  }
  return result;
}

SweepAndPruneOptions absolute(double sep) {
  SweepAndPruneOptions options;
  options.mode = SeparationMode::absolute;
  options.absolute_separation = sep;
  return options;
}

Eigen::MatrixXd uniform_points(int n, int dims, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd points(n, dims);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dims; ++d) points(i, d) = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }
  return points;
}

// Coordinates on a grid of step 0.25 (exact in binary), so many pairs sit at distance
// exactly sep when sep is a multiple of the step.
Eigen::MatrixXd grid_points(int n, int dims, int cells, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd points(n, dims);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dims; ++d) points(i, d) = 0.25 * static_cast<double>(rng() % cells);
  }
  return points;
}

TEST(SweepAndPruneOptions, DefaultsAreValidAndRelative) {
  const SweepAndPruneOptions options;
  EXPECT_EQ(options.Validate(), "");
  EXPECT_EQ(options.mode, SeparationMode::relative);
  EXPECT_EQ(options.relative_separation, 0.02);
}

TEST(SweepAndPruneOptions, EachBadValueIsNamed) {
  SweepAndPruneOptions options;
  options.relative_separation = -0.5;
  EXPECT_EQ(options.Validate(), "relative_separation = -0.5; violated: relative_separation > 0");
  options.relative_separation = std::nan("");
  EXPECT_NE(options.Validate().find("violated: relative_separation > 0"), std::string::npos);
  options.relative_separation = INFINITY;
  EXPECT_EQ(options.Validate(), "relative_separation = inf; violated: relative_separation is finite");

  options = SweepAndPruneOptions{};
  options.mode = SeparationMode::absolute;  // absolute_separation left unset
  EXPECT_EQ(options.Validate(), "absolute_separation = 0; violated: absolute_separation > 0");
  options.absolute_separation = 1.5;
  EXPECT_EQ(options.Validate(), "");
  options.relative_separation = -1;  // unused in absolute mode
  EXPECT_EQ(options.Validate(), "");

  EXPECT_THROW(cluster_sweep_and_prune(Eigen::MatrixXd::Zero(3, 2), absolute(0.0)), std::invalid_argument);
}

TEST(SweepAndPruneOptions, ModeSpellingRoundTrips) {
  for (SeparationMode mode : {SeparationMode::relative, SeparationMode::absolute}) {
    EXPECT_EQ(separation_mode_from_string(to_string(mode)), mode);
  }
  EXPECT_EQ(to_string(SeparationMode::relative), "relative");
  EXPECT_FALSE(separation_mode_from_string("Relative").has_value());
}

TEST(SweepAndPrune, MatchesBruteForceOnRandomPointsInOneToFiveDims) {
  std::uint64_t seed = 1;
  for (int dims = 1; dims <= 5; ++dims) {
    for (double degree : {0.3, 1.0, 2.0, 5.0}) {
      // sep giving about `degree` linked neighbours per point: n (2 sep)^dims = degree.
      const double sep = 0.5 * std::pow(degree / 400.0, 1.0 / dims);
      const Eigen::MatrixXd points = uniform_points(400, dims, seed++);
      const Clustering clustering = cluster_sweep_and_prune(points, absolute(sep));
      const BruteForce expected = brute_force(points, sep);
      ASSERT_EQ(clustering.label, expected.label) << "dims " << dims << " sep " << sep;
      EXPECT_EQ(clustering.overlapping_pairs, expected.edges);
      EXPECT_GE(clustering.candidate_pairs, clustering.overlapping_pairs);
      EXPECT_EQ(clustering.cluster_count, *std::max_element(expected.label.begin(), expected.label.end()) + 1);
      EXPECT_EQ(clustering.separation_used, sep);
      EXPECT_GT(clustering.cluster_count, 1);    // neither all merged
      EXPECT_LT(clustering.cluster_count, 400);  // nor all apart
    }
  }
}

TEST(SweepAndPrune, DistanceExactlySepIsNotAnOverlap) {
  // 1-D: 0, 1, 2 with sep 1 are three clusters; any larger sep chains them into one.
  Eigen::MatrixXd line(3, 1);
  line << 0.0, 1.0, 2.0;
  EXPECT_EQ(cluster_sweep_and_prune(line, absolute(1.0)).cluster_count, 3);
  EXPECT_EQ(cluster_sweep_and_prune(line, absolute(std::nextafter(1.0, 2.0))).cluster_count, 1);

  // 2-D: close in x, exactly sep apart in y: not linked.
  Eigen::MatrixXd pair(2, 2);
  pair << 0.0, 0.0, 0.1, 0.5;
  EXPECT_EQ(cluster_sweep_and_prune(pair, absolute(0.5)).cluster_count, 2);
  EXPECT_EQ(cluster_sweep_and_prune(pair, absolute(0.5000001)).cluster_count, 1);

  // Random grid data full of exact ties, against brute force.
  std::uint64_t seed = 100;
  for (int dims = 1; dims <= 5; ++dims) {
    // About 1.5 grid neighbours (Chebyshev <= 1 step) per point.
    const int cells = static_cast<int>(std::ceil(3.0 * std::pow(200.0, 1.0 / dims)));
    for (double sep : {0.25, 0.5}) {
      const Eigen::MatrixXd points = grid_points(300, dims, cells, seed++);
      const Clustering clustering = cluster_sweep_and_prune(points, absolute(sep));
      const BruteForce expected = brute_force(points, sep);
      ASSERT_EQ(clustering.label, expected.label) << "dims " << dims << " sep " << sep;
      EXPECT_EQ(clustering.overlapping_pairs, expected.edges);
      // The data do hold pairs at distance exactly sep, which a hair more would link.
      EXPECT_GT(brute_force(points, std::nextafter(sep, 1.0)).edges, expected.edges);
    }
  }
}

TEST(SweepAndPrune, LinksChainsTransitively) {
  // Consecutive points 0.9 apart, sep 1: one component although the ends are 2.7 apart.
  Eigen::MatrixXd chain(4, 2);
  chain << 0.0, 0.0, 0.9, 0.0, 1.8, 0.0, 2.7, 0.0;
  const Clustering clustering = cluster_sweep_and_prune(chain, absolute(1.0));
  EXPECT_EQ(clustering.cluster_count, 1);
  EXPECT_EQ(clustering.overlapping_pairs, 3);
  EXPECT_EQ(clustering.cluster_sizes, std::vector<int>{4});
}

TEST(SweepAndPrune, LabelsFollowFirstTemporalAppearance) {
  // Temporal order visits groups B, A, B, C, A, C where A, B, C are far apart in space.
  Eigen::MatrixXd points(6, 2);
  points << 10.0, 10.0,  // B
      0.0, 0.0,          // A
      10.1, 10.0,        // B
      -5.0, 20.0,        // C
      0.1, 0.1,          // A
      -5.0, 20.2;        // C
  const Clustering clustering = cluster_sweep_and_prune(points, absolute(1.0));
  EXPECT_EQ(clustering.label, (std::vector<int>{0, 1, 0, 2, 1, 2}));
  EXPECT_EQ(clustering.cluster_sizes, (std::vector<int>{2, 2, 2}));
  EXPECT_EQ(clustering.singleton_count(), 0);

  // Reversing time renumbers the groups by their new first appearance.
  const Eigen::MatrixXd reversed = points.colwise().reverse();
  EXPECT_EQ(cluster_sweep_and_prune(reversed, absolute(1.0)).label, (std::vector<int>{0, 1, 0, 2, 1, 2}));
}

TEST(SweepAndPrune, RelativeSeparationIsAFractionOfTheRmsRadius) {
  // Corners of a square of side 2 centred anywhere: every point is sqrt(2) from the centroid.
  Eigen::MatrixXd square(4, 2);
  square << 1.0, 1.0, 3.0, 1.0, 1.0, 3.0, 3.0, 3.0;
  EXPECT_DOUBLE_EQ(embedding_rms_radius(square), std::sqrt(2.0));

  SweepAndPruneOptions options;
  options.relative_separation = 1.5;  // sep = 2.1213 > side 2: all four linked
  Clustering clustering = cluster_sweep_and_prune(square, options);
  EXPECT_DOUBLE_EQ(clustering.embedding_scale, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(clustering.separation_used, 1.5 * std::sqrt(2.0));
  EXPECT_EQ(clustering.cluster_count, 1);
  options.relative_separation = 1.4;  // sep = 1.98 < 2: four singletons
  clustering = cluster_sweep_and_prune(square, options);
  EXPECT_EQ(clustering.cluster_count, 4);
  EXPECT_EQ(clustering.singleton_count(), 4);

  // The relative mode is the absolute mode at sep = fraction * scale.
  const Eigen::MatrixXd points = uniform_points(500, 3, 7);
  options.relative_separation = 0.1;
  const Clustering relative = cluster_sweep_and_prune(points, options);
  const Clustering same = cluster_sweep_and_prune(points, absolute(relative.separation_used));
  EXPECT_EQ(relative.label, same.label);
  EXPECT_DOUBLE_EQ(relative.separation_used, 0.1 * embedding_rms_radius(points));
  EXPECT_GT(relative.cluster_count, 1);
  EXPECT_LT(relative.cluster_count, 500);
}

TEST(SweepAndPrune, RelativeLabelsSurviveASixFoldScale) {
  // The embedding scale of two trials differed about six-fold at identical parameters
  // (method-notes): relative separation must give the same groups, an absolute one cannot.
  const Eigen::MatrixXd points = uniform_points(600, 3, 11);
  const Eigen::MatrixXd scaled = 6.0 * points;
  SweepAndPruneOptions options;
  options.relative_separation = 0.15;
  const Clustering small = cluster_sweep_and_prune(points, options);
  const Clustering large = cluster_sweep_and_prune(scaled, options);
  EXPECT_EQ(small.label, large.label);
  EXPECT_NEAR(large.embedding_scale, 6.0 * small.embedding_scale, 1e-12 * large.embedding_scale);
  EXPECT_GT(small.cluster_count, 10);
  EXPECT_LT(small.cluster_count, 600);

  // The same absolute sep on the scaled copy shatters it.
  const Clustering copied = cluster_sweep_and_prune(scaled, absolute(small.separation_used));
  EXPECT_GT(copied.cluster_count, 3 * small.cluster_count);
}

TEST(SweepAndPrune, DegenerateInputs) {
  // One point: one cluster, zero scale.
  const Clustering one = cluster_sweep_and_prune(Eigen::MatrixXd::Constant(1, 3, 2.5));
  EXPECT_EQ(one.label, std::vector<int>{0});
  EXPECT_EQ(one.cluster_count, 1);
  EXPECT_EQ(one.embedding_scale, 0.0);

  // Identical points: one cluster in both modes (relative sep is 0 here).
  const Eigen::MatrixXd same = Eigen::MatrixXd::Constant(7, 2, -1.25);
  const Clustering relative = cluster_sweep_and_prune(same);
  EXPECT_EQ(relative.cluster_count, 1);
  EXPECT_EQ(relative.cluster_sizes, std::vector<int>{7});
  EXPECT_EQ(relative.separation_used, 0.0);
  const Clustering absolute_mode = cluster_sweep_and_prune(same, absolute(0.1));
  EXPECT_EQ(absolute_mode.cluster_count, 1);
  EXPECT_EQ(absolute_mode.overlapping_pairs, 21);

  // No points: no clusters.
  const Clustering none = cluster_sweep_and_prune(Eigen::MatrixXd(0, 3));
  EXPECT_EQ(none.cluster_count, 0);
  EXPECT_TRUE(none.label.empty());

  // 1-D with duplicates and gaps.
  Eigen::MatrixXd line(6, 1);
  line << 5.0, 0.0, 5.0, 0.3, 9.0, 0.6;
  const Clustering clustering = cluster_sweep_and_prune(line, absolute(0.31));
  EXPECT_EQ(clustering.label, (std::vector<int>{0, 1, 0, 1, 2, 1}));
  EXPECT_EQ(clustering.sweep_dimension, 0);

  // No columns or a non-finite coordinate are errors.
  EXPECT_THROW(cluster_sweep_and_prune(Eigen::MatrixXd(4, 0)), std::invalid_argument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(3, 2);
  bad(1, 1) = std::nan("");
  EXPECT_THROW(cluster_sweep_and_prune(bad), std::invalid_argument);
}

TEST(SweepAndPrune, SweepsTheDimensionWithFewestOverlaps) {
  // Spread along x, all equal in y: every y interval overlaps, few x intervals do.
  Eigen::MatrixXd points(50, 2);
  for (int i = 0; i < 50; ++i) points.row(i) << 0.1 * i, 0.0;
  Clustering clustering = cluster_sweep_and_prune(points, absolute(0.15));
  EXPECT_EQ(clustering.sweep_dimension, 0);
  EXPECT_EQ(clustering.candidate_pairs, 49);  // only neighbours 0.1 apart
  EXPECT_EQ(clustering.cluster_count, 1);

  const Eigen::MatrixXd swapped = points.rowwise().reverse();
  clustering = cluster_sweep_and_prune(swapped, absolute(0.15));
  EXPECT_EQ(clustering.sweep_dimension, 1);
  EXPECT_EQ(clustering.candidate_pairs, 49);
}

}  // namespace
}  // namespace mv
