#include "engine/vocab/behavior.hpp"

#include <gtest/gtest.h>

namespace mv {
namespace {

TEST(Transitions, CountConsecutiveSegmentsWithinAStreamOnly) {
  // Stream 0: 0 1 0 1 2; stream 1: 2 2 0.
  const std::vector<int> primitive_of = {0, 1, 0, 1, 2, 2, 2, 0};
  const std::vector<int> stream_of = {0, 0, 0, 0, 0, 1, 1, 1};
  const Eigen::MatrixXi c = transition_counts(primitive_of, stream_of, 3);
  Eigen::MatrixXi expected(3, 3);
  expected << 0, 2, 0, 1, 0, 1, 1, 0, 1;  // 2->2 once (in stream 1); the break 2|2 is not counted
  EXPECT_EQ(c, expected);
  const Eigen::MatrixXd p = transition_probabilities(c);
  EXPECT_DOUBLE_EQ(p(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(p(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(p(0, 1), 1.0);
}

TEST(Transitions, RowsWithoutSuccessorsStayZero) {
  const Eigen::MatrixXd p = transition_probabilities(transition_counts({0, 1}, {0, 0}, 2));
  EXPECT_DOUBLE_EQ(p.row(1).sum(), 0.0);
  EXPECT_DOUBLE_EQ(p.row(0).sum(), 1.0);
}

TEST(Behaviors, ComponentsAreThePrimitivesOfTheirSegments) {
  const std::vector<Behavior> b = behaviors_from_labels({0, 0, 1, 0, 1}, 2, {3, 1, 2, 3, 0});
  EXPECT_EQ(b[0].components, (std::vector<int>{1, 3}));
  EXPECT_EQ(b[0].segments, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(b[1].components, (std::vector<int>{0, 2}));
}

TEST(ValidTransitions, NeedSomeSampleEndNearSomeSampleStart) {
  // 2 frames × 1 DOF per sample. Module 0 ends at 10 or 50; module 1 starts at 12 or 90;
  // module 2 starts at 30. Each sample is one exemplar (weight 1), a third sample of module
  // 0 mixes its two exemplars half and half (ends at 30).
  auto module = [](std::vector<std::pair<float, float>> start_end) {
    PrimitiveModule m;
    const Eigen::Index e = static_cast<Eigen::Index>(start_end.size());
    m.exemplar_vectors.resize(e, 2);
    for (Eigen::Index s = 0; s < e; ++s) m.exemplar_vectors.row(s) << start_end[s].first, start_end[s].second;
    m.sample_weights = Eigen::MatrixXd::Identity(e, e);
    return m;
  };
  std::vector<PrimitiveModule> modules = {module({{0, 10}, {0, 50}}), module({{12, 0}, {90, 0}}), module({{30, 0}})};
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> tested(3, 3);
  tested.setOnes();
  tested(2, 2) = 0;
  const auto valid = valid_transitions(modules, 2, tested, HopOptions{5.0});
  EXPECT_EQ(valid(0, 1), 1);  // |10 - 12| = 2 <= 5
  EXPECT_EQ(valid(0, 2), 0);  // nearest |50 - 30| = 20
  EXPECT_EQ(valid(1, 1), 0);  // ends at 0, starts at 12 or 90
  EXPECT_EQ(valid(2, 2), 0);  // not tested
  EXPECT_EQ(valid_transitions(modules, 2, tested, HopOptions{25.0})(0, 2), 1);
  // A mixed sample of module 0 ends at 0.5 · 10 + 0.5 · 50 = 30: now 0 -> 2 is valid.
  modules[0].sample_weights.conservativeResize(3, 2);
  modules[0].sample_weights.row(2) << 0.5, 0.5;
  EXPECT_EQ(valid_transitions(modules, 2, tested, HopOptions{5.0})(0, 2), 1);
}

TEST(HopDistance, IsTheRmsOverDofsAtTheSeam) {
  Eigen::VectorXf a(6), b(6);
  a << 0, 0, 0, 1, 2, 3;  // 2 frames × 3 DOFs: last frame (1, 2, 3)
  b << 1, 0, 3, 9, 9, 9;  // first frame (1, 0, 3)
  EXPECT_NEAR(hop_distance(a, b, 2), std::sqrt(4.0 / 3.0), 1e-12);
}

TEST(Behavior, PosturesWholeTurnsApartAreTheSamePosture) {
  const Eigen::Vector3d a(10.0, 370.0, -175.0);
  const Eigen::Vector3d b(13.0, 10.0, 185.0);  // 3 degrees, a whole turn, and -175 = 185 - 360
  EXPECT_NEAR(posture_hop(a, b), std::sqrt(9.0 / 3.0), 1e-12);
  EXPECT_GT(posture_hop(a, Eigen::Vector3d(100.0, 10.0, 185.0), 5.0), 5.0);  // stops early, still above the limit
}

}  // namespace
}  // namespace mv
