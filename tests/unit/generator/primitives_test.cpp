// Primitives and behaviors: time profile, exact ends, and a grammar whose postures chain.

#include "engine/generator/primitives.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "engine/generator/cmu_skeleton.hpp"

namespace mv {
namespace {

TEST(Primitives, NamesRoundTrip) {
  for (int k = 0; k < kPrimitiveKindCount; ++k) {
    const auto kind = static_cast<PrimitiveKind>(k);
    EXPECT_EQ(primitive_kind_from_string(to_string(kind)), kind);
    EXPECT_EQ(primitive_spec(kind).kind, kind);
  }
  for (int k = 0; k < kBehaviorKindCount; ++k) {
    const auto kind = static_cast<BehaviorKind>(k);
    EXPECT_EQ(behavior_kind_from_string(to_string(kind)), kind);
    EXPECT_EQ(behavior_spec(kind).kind, kind);
  }
  EXPECT_EQ(to_string(PrimitiveKind::kReachOut), "reach_out");
  EXPECT_EQ(to_string(BehaviorKind::kPunching), "punching");
  EXPECT_FALSE(primitive_kind_from_string("Reach_out").has_value());
  EXPECT_FALSE(behavior_kind_from_string("dancing").has_value());
}

TEST(Primitives, MinimumJerkProfile) {
  EXPECT_EQ(minimum_jerk(0.0), 0.0);
  EXPECT_EQ(minimum_jerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(minimum_jerk(0.5), 0.5);
  for (double u : {0.1, 0.25, 0.4}) EXPECT_NEAR(minimum_jerk(u) + minimum_jerk(1 - u), 1.0, 1e-15);
  // σ'(u) = 30u²(1-u)²: zero at both ends, 1.875 at the middle.
  const double h = 1e-6;
  EXPECT_NEAR(minimum_jerk(h) / h, 0.0, 1e-8);
  EXPECT_NEAR((1.0 - minimum_jerk(1.0 - h)) / h, 0.0, 1e-8);
  EXPECT_NEAR((minimum_jerk(0.5 + h) - minimum_jerk(0.5 - h)) / (2 * h), 1.875, 1e-6);
}

// Every behavior, with its cycle performed twice, is a chain of postures that starts and ends
// at idle: each primitive ends where the next one starts.
TEST(Primitives, BehaviorsChainPosturesFromIdleToIdle) {
  for (int k = 0; k < kBehaviorKindCount; ++k) {
    const BehaviorSpec& b = behavior_spec(static_cast<BehaviorKind>(k));
    ASSERT_FALSE(b.cycle.empty());
    EXPECT_GE(b.min_cycles, 1);
    EXPECT_LE(b.min_cycles, b.max_cycles);
    std::vector<PrimitiveKind> sequence = b.entry;
    for (int c = 0; c < 2; ++c) sequence.insert(sequence.end(), b.cycle.begin(), b.cycle.end());
    sequence.insert(sequence.end(), b.exit.begin(), b.exit.end());
    EXPECT_EQ(primitive_spec(sequence.front()).from, PostureKind::kIdle) << to_string(b.kind);
    EXPECT_EQ(primitive_spec(sequence.back()).to, PostureKind::kIdle) << to_string(b.kind);
    for (std::size_t i = 0; i + 1 < sequence.size(); ++i) {
      EXPECT_EQ(primitive_spec(sequence[i]).to, primitive_spec(sequence[i + 1]).from)
          << to_string(b.kind) << ": " << to_string(sequence[i]) << " -> " << to_string(sequence[i + 1]);
    }
  }
}

TEST(Primitives, EveryPrimitiveBelongsToExactlyOneBehavior) {
  std::vector<int> owners(kPrimitiveKindCount, 0);
  for (int k = 0; k < kBehaviorKindCount; ++k) {
    const BehaviorSpec& b = behavior_spec(static_cast<BehaviorKind>(k));
    std::vector<PrimitiveKind> all = b.entry;
    all.insert(all.end(), b.cycle.begin(), b.cycle.end());
    all.insert(all.end(), b.exit.begin(), b.exit.end());
    std::vector<bool> seen(kPrimitiveKindCount, false);
    for (PrimitiveKind p : all) seen[static_cast<int>(p)] = true;
    for (int p = 0; p < kPrimitiveKindCount; ++p) owners[p] += seen[p];
  }
  for (int p = 0; p < kPrimitiveKindCount; ++p) EXPECT_EQ(owners[p], 1) << to_string(static_cast<PrimitiveKind>(p));
}

TEST(Primitives, PerformanceStartsWhereAskedAndEndsAtItsTarget) {
  std::mt19937_64 rng(5);
  Eigen::VectorXd start = sample_posture(PostureKind::kIdle, 1.0, rng);
  const PrimitiveVariation variation{1.0, 0.25};
  for (int k = 0; k < kPrimitiveKindCount; ++k) {
    const auto kind = static_cast<PrimitiveKind>(k);
    const PrimitiveSpec& spec = primitive_spec(kind);
    const Eigen::VectorXd from = sample_posture(spec.from, 1.0, rng);
    const PrimitiveInstance p = perform_primitive(kind, from, variation, rng);
    EXPECT_EQ(primitive_posture(p, 0.0), from) << to_string(kind);
    EXPECT_LT((primitive_posture(p, 1.0) - p.end).cwiseAbs().maxCoeff(), 1e-12) << to_string(kind);
    EXPECT_GE(p.duration_s, spec.duration_s * 0.75 - 1e-12);
    EXPECT_LE(p.duration_s, spec.duration_s * 1.25 + 1e-12);
    if (!spec.returns_to_start) {
      // The bump never exceeds 15 % of a channel's travel.
      EXPECT_TRUE((p.bump.array().abs() <= 0.15 * (p.end - p.start).array().abs() + 1e-12).all()) << to_string(kind);
    }
  }
  // Without variation a performance ends exactly at the base posture of its target.
  std::mt19937_64 a(1), b(2);
  const PrimitiveInstance reach = perform_primitive(PrimitiveKind::kReachOut, start, {0.0, 0.0}, a);
  EXPECT_EQ(reach.end, sample_posture(PostureKind::kReach, 0.0, b));
  EXPECT_DOUBLE_EQ(reach.duration_s, 0.9);
  EXPECT_EQ(reach.bump.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Primitives, CircleDrawsALoopThatCloses) {
  std::mt19937_64 rng(9);
  const Eigen::VectorXd front = sample_posture(PostureKind::kCircleFront, 0.0, rng);
  const PrimitiveInstance c = perform_primitive(PrimitiveKind::kCircle, front, {0.0, 0.0}, rng);
  EXPECT_DOUBLE_EQ(c.loop_radius_deg, 16.0);
  const int arm = cmu_rotation_column(kRightArm);
  // Quarter, half and three quarters of the loop: (r, r), (0, 2r), (-r, r) off the start.
  const double r = c.loop_radius_deg;
  EXPECT_NEAR(primitive_posture(c, 0.25)[arm] - front[arm], r, 1e-9);
  EXPECT_NEAR(primitive_posture(c, 0.25)[arm + 1] - front[arm + 1], r, 1e-9);
  EXPECT_NEAR(primitive_posture(c, 0.5)[arm] - front[arm], 0.0, 1e-9);
  EXPECT_NEAR(primitive_posture(c, 0.5)[arm + 1] - front[arm + 1], 2 * r, 1e-9);
  EXPECT_NEAR(primitive_posture(c, 0.75)[arm] - front[arm], -r, 1e-9);
  EXPECT_LT((primitive_posture(c, 1.0) - front).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Primitives, RejectsAStartOfTheWrongSize) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(perform_primitive(PrimitiveKind::kHold, Eigen::VectorXd::Zero(10), {}, rng), std::invalid_argument);
}

}  // namespace
}  // namespace mv
