// Label-free parameter selection on designed data: connectivity picks k, the elbow the
// intrinsic dimension; primitives performed only in a fixed cycle form one behavior, pairs
// performed in alternation form one behavior per pair; the selection is deterministic and
// derive with auto records what it chose.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/vocab/auto_select.hpp"

namespace mv {
namespace {

/// Segments of four groups far apart, each a noisy 2-D patch embedded in 60 dimensions,
/// performed in the order `group_of`. `paired`: a and b, and c and d, are nearer each other
/// (50) than the pairs are (about 280).
SegmentSet performed(const std::vector<int>& group_of, bool paired = false) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int dims = 60;
  Eigen::MatrixXd centres = Eigen::MatrixXd::Zero(4, dims);
  for (int g = 0; g < 4; ++g) {
    if (paired) {
      centres(g, g / 2) = 200.0;
      centres(g, 5) = 50.0 * (g % 2);
    } else {
      centres(g, g) = 200.0;
    }
  }
  Eigen::MatrixXd plane = Eigen::MatrixXd::Zero(2, dims);
  plane(0, 10) = 1.0;
  plane(1, 11) = 1.0;
  SegmentSet set;
  set.normalized_frames = 1;
  const int n = static_cast<int>(group_of.size());
  set.vectors.resize(n, dims);
  for (int i = 0; i < n; ++i) {
    const int g = group_of[static_cast<size_t>(i)];
    Eigen::RowVectorXd x = centres.row(g) + 3.0 * noise(rng) * plane.row(0) + 3.0 * noise(rng) * plane.row(1);
    for (int c = 0; c < dims; ++c) x[c] += 0.01 * noise(rng);
    set.vectors.row(i) = x.cast<float>();
  }
  set.stream_of.assign(static_cast<size_t>(n), 0);
  set.durations_s.assign(static_cast<size_t>(n), 1.0);
  return set;
}

/// The four groups performed in turn (a, b, c, d, a, b, ...): consecutive segments are
/// temporal neighbours.
SegmentSet four_groups(int per_group) {
  std::vector<int> order;
  for (int i = 0; i < 4 * per_group; ++i) order.push_back(i % 4);
  return performed(order);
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
    EXPECT_TRUE(p.components[static_cast<size_t>(i)] > 1 || !(p.geodesic_correlation[static_cast<size_t>(i)] >= 0.99))
        << i;
  }
  // The residual variance falls with the dimension up to the elbow, and the elbow is where
  // the next dimension stops helping by elbow_drop of the first dimension's value.
  ASSERT_GE(p.residual_variance.size(), p.chosen_dims);
  if (p.chosen_dims < p.residual_variance.size()) {
    EXPECT_LT(p.residual_variance[p.chosen_dims - 1] - p.residual_variance[p.chosen_dims],
              base.auto_options.elbow_drop * p.residual_variance[0]);
  }
  // The separation is the middle of a run of the recorded curve with the same clusters.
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
  // The four designed groups are the four primitives, and, performed only in one cycle,
  // they are one behavior: no clustering follows the order better than chance.
  EXPECT_EQ(v.primitive_count, 4);
  for (size_t i = 4; i < v.primitive_of.size(); ++i) EXPECT_EQ(v.primitive_of[i], v.primitive_of[i % 4]) << i;
  EXPECT_EQ(v.behavior_count, 1);
  for (const double x : a.evidence.behaviors.dims_score) EXPECT_LE(x, 0.0);
  std::printf("[ auto ] k %d dims %d separation %.4f -> %d primitives; behaviors: k %d dims %d separation %.4f -> %d\n",
              v.primitive_k, v.primitive_dims, v.primitive_separation, v.primitive_count, v.behavior_k, v.behavior_dims,
              v.behavior_separation, v.behavior_count);
}

// Two behaviors, each a pair of nearby primitives performed in alternation (a b a b ...,
// then c d c d ..., then a b again, ...): the selection takes the separation where each pair
// merges and the pairs stay apart, not the primitives (alternation: below chance) nor one
// behavior; the primitives, chosen after, are finer than the behaviors and fall within them. (With the four groups
// equally far apart the second pass cannot tell the pairs: every temporal neighbour, frequent or once per block, is the
// same WTN edge; issue #5.)
TEST(AutoSelect, AlternatingPairsAreOneBehaviorEach) {
  std::vector<int> order;
  for (int block = 0; block < 6; ++block) {
    for (int i = 0; i < 16; ++i) order.push_back(2 * (block % 2) + i % 2);
  }
  const SegmentSet set = performed(order, true);
  VocabularyOptions automatic;
  automatic.sampling.samples = 3;
  automatic.auto_select = true;
  const Vocabulary v = derive_vocabulary(set, automatic);
  std::printf("[ auto, alternating pairs ] %d primitives, %d behaviors (behavior dims %d, separation %.4f)\n",
              v.primitive_count, v.behavior_count, v.behavior_dims, v.behavior_separation);
  ASSERT_EQ(v.behavior_count, 2);
  for (size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(v.behavior_of[i], v.behavior_of[order[i] < 2 ? 0 : 16]) << i;
  }
  // Every primitive's segments share one behavior, and primitives outnumber behaviors. (Not
  // the four groups: in the first embedding one pair's two groups fall together, and two
  // segments at a block change form a primitive of their own.)
  EXPECT_GT(v.primitive_count, v.behavior_count);
  std::vector<int> behavior_of_primitive(static_cast<size_t>(v.primitive_count), -1);
  for (size_t i = 0; i < order.size(); ++i) {
    int& b = behavior_of_primitive[static_cast<size_t>(v.primitive_of[i])];
    if (b < 0) b = v.behavior_of[i];
    EXPECT_EQ(v.behavior_of[i], b) << i;
  }
  EXPECT_NE(v.behavior_of[0], v.behavior_of[16]);
  ASSERT_TRUE(v.selection.has_value());
  const PassSelection& b = v.selection->behaviors;
  // The recorded scores peak inside the run of separations the choice came from.
  size_t peak = 0;
  const auto score = [&](size_t i) { return behavior_score(b.modularity[i], b.stability[i], automatic.auto_options); };
  for (size_t i = 1; i < b.modularity.size(); ++i) {
    if (score(i) > score(peak)) peak = i;
  }
  EXPECT_GE(static_cast<int>(peak), b.plateau_first);
  EXPECT_LE(static_cast<int>(peak), b.plateau_last);
}

// The PCA baseline under auto: the behavior pass's input (the first embedding) has fewer
// columns than max_dims, and PCA cannot give more dimensions than its input.
TEST(AutoSelect, PcaChoosesNoMoreDimensionsThanItsInput) {
  VocabularyOptions pca;
  pca.primitive_embedding.mode = EmbeddingMode::pca;
  pca.behavior_embedding.mode = EmbeddingMode::pca;
  const AutoSelection a = select_parameters(four_groups(20), pca);
  EXPECT_LE(a.evidence.behaviors.residual_variance.size(), a.options.primitive_embedding.dims);
  EXPECT_LE(a.options.behavior_embedding.dims, a.options.primitive_embedding.dims);
}

}  // namespace
}  // namespace mv
