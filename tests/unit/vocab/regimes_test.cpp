#include "engine/vocab/regimes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/eval/clustering_metrics.hpp"
#include "engine/numeric/random.hpp"
#include "engine/vocab/vocabulary.hpp"

namespace mv {
namespace {

// Segment statistics of a designed take: regimes A, B, A, C of 15, 12, 10 and 14 segments,
// each a different mean in three columns, with per-segment noise one tenth of the spacing.
struct DesignedTake {
  Eigen::MatrixXd statistics;
  std::vector<int> regime;
  std::vector<std::uint8_t> is_angle;
};

DesignedTake designed_take(double noise = 0.1) {
  const double means[3][3] = {{0, 0, 0}, {1, 0, 1}, {0, 1, -1}};
  const std::pair<int, int> runs[] = {{0, 15}, {1, 12}, {0, 10}, {2, 14}};
  std::mt19937_64 rng(3);
  auto gauss = [noise](std::mt19937_64& r) { return noise * standard_normal(r); };
  DesignedTake t;
  for (const auto& [regime, count] : runs) {
    for (int i = 0; i < count; ++i) t.regime.push_back(regime);
  }
  // Columns: three informative angles (tens of degrees), one still joint (0.05° of noise),
  // one constant channel.
  t.statistics.resize(static_cast<Eigen::Index>(t.regime.size()), 5);
  for (Eigen::Index i = 0; i < t.statistics.rows(); ++i) {
    for (int c = 0; c < 3; ++c) t.statistics(i, c) = 30.0 * (means[t.regime[i]][c] + gauss(rng));
    t.statistics(i, 3) = 0.05 * gauss(rng) / noise;
    t.statistics(i, 4) = 7.0;
  }
  t.is_angle = {1, 1, 1, 1, 1};
  return t;
}

TEST(Regimes, StandardizingLeavesOutStillAndConstantColumns) {
  const DesignedTake t = designed_take();
  const Eigen::MatrixXd z = standardized_columns(t.statistics, t.is_angle, 1.0);
  ASSERT_EQ(z.cols(), 3);
  for (Eigen::Index c = 0; c < 3; ++c) {
    EXPECT_NEAR(z.col(c).mean(), 0.0, 1e-12);
    EXPECT_NEAR(z.col(c).squaredNorm() / static_cast<double>(z.rows()), 1.0, 1e-12);
    EXPECT_NEAR(z(5, c),
                (t.statistics(5, c) - t.statistics.col(c).mean()) /
                    std::sqrt((t.statistics.col(c).array() - t.statistics.col(c).mean()).square().mean()),
                1e-12);
  }
  // Not an angle: a small spread is kept (only angles have a floor in degrees).
  std::vector<std::uint8_t> positions = t.is_angle;
  positions[3] = 0;
  EXPECT_EQ(standardized_columns(t.statistics, positions, 1.0).cols(), 4);
  // Everything left out: one column of zeros, so an embedding still has a column.
  const Eigen::MatrixXd none = standardized_columns(t.statistics.rightCols(1), {1}, 1.0);
  EXPECT_EQ(none.cols(), 1);
  EXPECT_EQ(none.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Regimes, TemporalContextAveragesNeighboursOfTheSameStreamOnly) {
  Eigen::MatrixXd x(5, 1);
  x << 0, 3, 6, 100, 200;
  const Eigen::MatrixXd c = temporal_context(x, {0, 0, 0, 1, 1}, 1);
  EXPECT_DOUBLE_EQ(c(0, 0), 1.5);
  EXPECT_DOUBLE_EQ(c(1, 0), 3.0);
  EXPECT_DOUBLE_EQ(c(2, 0), 4.5);
  EXPECT_DOUBLE_EQ(c(3, 0), 150.0);
  EXPECT_DOUBLE_EQ(c(4, 0), 150.0);
  EXPECT_EQ(temporal_context(x, {0, 0, 0, 1, 1}, 0), x);
}

TEST(Regimes, ASwitchBetweenRegimesIsFoundWithTheNumberOfRegimes) {
  const DesignedTake t = designed_take();
  const Eigen::MatrixXd z = standardized_columns(t.statistics, t.is_angle, 1.0);
  const RegimeChoice choice = choose_regimes(z, RegimeOptions{});
  ASSERT_EQ(choice.clustering.cluster_count, 3);
  // Labels by first appearance: A = 0, B = 1, C = 2, and A's return is A again.
  EXPECT_EQ(choice.clustering.label, t.regime);
  ASSERT_EQ(choice.counts_tried.front(), 2);
  ASSERT_EQ(choice.counts_tried.back(), 12);
  const auto best = std::max_element(choice.silhouettes.begin(), choice.silhouettes.end());
  EXPECT_EQ(choice.counts_tried[static_cast<std::size_t>(best - choice.silhouettes.begin())], 3);
}

TEST(Regimes, NoisySegmentsInsideARegimeAreSmoothedByTheirNeighbours) {
  // Noise at 0.45 of the spacing: single segments stray towards other regimes; with one
  // neighbour either side they come back, without context some do not.
  DesignedTake t = designed_take(0.45);
  const Eigen::MatrixXd z = standardized_columns(t.statistics, t.is_angle, 1.0);
  std::vector<int> streams(t.regime.size(), 0);
  RegimeOptions o;
  o.min_behaviors = o.max_behaviors = 3;
  auto agreement = [&](const std::vector<int>& label) {
    return compare_clusterings(t.regime, label).adjusted_rand_index;
  };
  const double with = agreement(choose_regimes(temporal_context(z, streams, 1), o).clustering.label);
  const double without = agreement(choose_regimes(z, o).clustering.label);
  EXPECT_GT(with, without);
  EXPECT_GE(with, 0.8);
}

TEST(Regimes, TooFewOrIdenticalSegmentsAreOneBehavior) {
  const RegimeChoice two = choose_regimes(Eigen::MatrixXd::Random(2, 3), RegimeOptions{});
  EXPECT_EQ(two.clustering.cluster_count, 1);
  EXPECT_EQ(two.clustering.label, (std::vector<int>{0, 0}));
  const RegimeChoice same = choose_regimes(Eigen::MatrixXd::Ones(6, 2), RegimeOptions{});
  EXPECT_EQ(same.clustering.cluster_count, 1);
  EXPECT_TRUE(same.counts_tried.empty());
}

TEST(Regimes, DeriveVocabularyGroupsBehaviorsByRegimes) {
  const DesignedTake t = designed_take();
  SegmentSet s;
  s.normalized_frames = 4;
  const Eigen::Index n = t.statistics.rows();
  // Segment vectors: a ramp per regime, so that primitives exist; statistics drive behaviors.
  s.vectors.resize(n, 4 * 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int f = 0; f < 4; ++f) {
      s.vectors(i, 2 * f) = static_cast<float>(f * (1 + t.regime[i]) + 0.01 * i);
      s.vectors(i, 2 * f + 1) = static_cast<float>(-f + 0.02 * i);
    }
  }
  s.stream_of.assign(static_cast<std::size_t>(n), 0);
  s.durations_s.assign(static_cast<std::size_t>(n), 0.5);
  VocabularyOptions o;
  o.sampling.samples = 2;
  o.behavior_grouping = BehaviorGrouping::regimes;
  EXPECT_THROW(derive_vocabulary(s, o), std::invalid_argument);  // no statistics
  s.statistics = t.statistics;
  s.statistic_is_angle = t.is_angle;
  const Vocabulary v = derive_vocabulary(s, o);
  EXPECT_EQ(v.behavior_count, 3);
  EXPECT_EQ(v.behavior_of, t.regime);
  EXPECT_EQ(v.embedding2.rows(), n);
  EXPECT_EQ(v.regime_counts.size(), v.regime_silhouettes.size());
  // Every behavior's components are the primitives of its segments.
  for (const Behavior& b : v.behaviors) {
    for (const int seg : b.segments) {
      EXPECT_TRUE(std::find(b.components.begin(), b.components.end(), v.primitive_of[static_cast<std::size_t>(seg)]) !=
                  b.components.end());
    }
  }
}

}  // namespace
}  // namespace mv
