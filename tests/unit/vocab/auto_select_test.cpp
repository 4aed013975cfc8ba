// Label-free parameter selection: the plateau rule on designed counts; on designed data the
// choices follow the data (connectivity picks k, the elbow picks the intrinsic dimension,
// the plateau separates well-separated groups); the selection is deterministic and derive
// with auto records what it chose.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/vocab/auto_select.hpp"

namespace mv {
namespace {

TEST(WidestPlateau, LongestRunOfInformativeCountsFirstOnTies) {
  EXPECT_EQ(widest_plateau({9, 7, 7, 7, 5, 5, 1, 1, 1, 1}, 9), (std::pair{1, 3}));  // 1s and N excluded
  EXPECT_EQ(widest_plateau({9, 9, 9, 4, 4, 3, 3}, 9), (std::pair{3, 4}));
  EXPECT_EQ(widest_plateau({10, 10, 1}, 10), (std::pair{-1, -1}));
  EXPECT_EQ(widest_plateau({}, 3), (std::pair{-1, -1}));
}

/// Four groups of segments far apart, each a noisy 2-D patch embedded in 60 dimensions,
/// performed in turn (a, b, c, d, a, b, ...), so consecutive segments are temporal neighbours.
SegmentSet four_groups(int per_group) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int dims = 60;
  Eigen::MatrixXd centres = Eigen::MatrixXd::Zero(4, dims);
  for (int g = 0; g < 4; ++g) centres(g, g) = 200.0;
  Eigen::MatrixXd plane = Eigen::MatrixXd::Zero(2, dims);
  plane(0, 10) = 1.0;
  plane(1, 11) = 1.0;
  SegmentSet set;
  set.normalized_frames = 1;
  set.vectors.resize(4 * per_group, dims);
  for (int i = 0; i < 4 * per_group; ++i) {
    const int g = i % 4;
    Eigen::RowVectorXd x = centres.row(g) + 3.0 * noise(rng) * plane.row(0) + 3.0 * noise(rng) * plane.row(1);
    for (int c = 0; c < dims; ++c) x[c] += 0.01 * noise(rng);
    set.vectors.row(i) = x.cast<float>();
  }
  set.stream_of.assign(static_cast<size_t>(4 * per_group), 0);
  set.durations_s.assign(static_cast<size_t>(4 * per_group), 1.0);
  return set;
}

TEST(AutoSelect, ChoicesFollowDesignedDataAndAreRecorded) {
  const SegmentSet set = four_groups(40);
  VocabularyOptions base;
  base.sampling.samples = 3;
  const AutoSelection a = select_parameters(set, base);
  const AutoSelection again = select_parameters(set, base);
  const PassSelection& p = a.evidence.primitives;
  // Connectivity: the chosen k is connected, and every smaller candidate tried was either
  // disconnected or unstable.
  ASSERT_FALSE(p.k.empty());
  const auto at = std::find(p.k.begin(), p.k.end(), p.chosen_k) - p.k.begin();
  ASSERT_LT(at, static_cast<long>(p.k.size()));
  EXPECT_EQ(p.components[static_cast<size_t>(at)], 1);
  for (long i = 0; i < at; ++i) {
    EXPECT_TRUE(p.components[static_cast<size_t>(i)] > 1 || !(p.geodesic_correlation[static_cast<size_t>(i)] >= 0.99)) << i;
  }
  // The residual variance falls with the dimension up to the elbow, and the elbow is where
  // the next dimension stops helping by elbow_drop.
  ASSERT_GE(p.residual_variance.size(), p.chosen_dims);
  if (p.chosen_dims < p.residual_variance.size()) {
    EXPECT_LT(p.residual_variance[p.chosen_dims - 1] - p.residual_variance[p.chosen_dims], base.auto_options.elbow_drop);
  }
  // The separation is the middle of a plateau of the recorded curve.
  ASSERT_GE(p.plateau_first, 0);
  EXPECT_EQ(p.clusters[static_cast<size_t>(p.plateau_first)], p.clusters[static_cast<size_t>(p.plateau_last)]);
  EXPECT_GT(p.chosen_separation, p.separations[static_cast<size_t>(p.plateau_first)] * 0.999);
  EXPECT_LT(p.chosen_separation, p.separations[static_cast<size_t>(p.plateau_last)] * 1.001);
  // Deterministic.
  EXPECT_EQ(again.evidence.primitives.chosen_separation, p.chosen_separation);
  EXPECT_EQ(again.options.behavior_embedding.k, a.options.behavior_embedding.k);

  // derive with auto: the chosen values are what the passes used, the evidence is kept.
  VocabularyOptions automatic = base;
  automatic.auto_select = true;
  const Vocabulary v = derive_vocabulary(set, automatic);
  ASSERT_TRUE(v.selection.has_value());
  EXPECT_EQ(v.primitive_k, p.chosen_k);
  EXPECT_EQ(v.primitive_dims, p.chosen_dims);
  EXPECT_EQ(v.primitive_separation, p.chosen_separation);
  EXPECT_EQ(v.embedding1.cols(), p.chosen_dims);
  // The four designed groups are the four primitives.
  EXPECT_EQ(v.primitive_count, 4);
  for (size_t i = 4; i < v.primitive_of.size(); ++i) EXPECT_EQ(v.primitive_of[i], v.primitive_of[i % 4]) << i;
  std::printf("[ auto ] k %d dims %d separation %.4f -> %d primitives; behaviors: k %d dims %d separation %.4f -> %d\n",
              v.primitive_k, v.primitive_dims, v.primitive_separation, v.primitive_count, v.behavior_k, v.behavior_dims,
              v.behavior_separation, v.behavior_count);
}

}  // namespace
}  // namespace mv
