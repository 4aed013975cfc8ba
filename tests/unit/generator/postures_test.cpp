// Postures: the words of ArmAngles are checked through forward kinematics (a second path
// from joint angles to geometry), and every named posture puts the hands where its name says.

#include "engine/generator/postures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include "engine/generator/cmu_skeleton.hpp"
#include "engine/skeleton/forward_kinematics.hpp"

namespace mv {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Pose pose_of(const Eigen::VectorXd& posture) {
  static const Skeleton skeleton = cmu_skeleton();
  std::vector<float> frame(posture.size());
  for (Eigen::Index i = 0; i < posture.size(); ++i) frame[i] = static_cast<float>(posture[i]);
  Pose pose;
  forward_kinematics(skeleton, frame, pose);
  return pose;
}

Eigen::Vector3d unit(const Eigen::Vector3d& v) { return v.normalized(); }

// With the torso upright and the root unrotated the chest frame is the world frame, so the
// upper arm must point along (sin az cos h, sin h, cos az cos h) (x mirrored for the right).
TEST(Postures, ArmAnglesMeanWhatTheySay) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    ArmAngles arm;
    arm.azimuth = 5 + 170 * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
    arm.height = -85 + 170 * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
    arm.twist = -90 + 180 * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
    arm.elbow_flex = 150 * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
    Eigen::VectorXd posture = Eigen::VectorXd::Zero(kCmuChannelCount);
    set_arm(posture, Side::kLeft, arm);
    set_arm(posture, Side::kRight, arm);
    const Pose p = pose_of(posture);
    const double az = arm.azimuth * kDeg, h = arm.height * kDeg;
    const Eigen::Vector3d left(std::sin(az) * std::cos(h), std::sin(h), std::cos(az) * std::cos(h));
    const Eigen::Vector3d right(-left.x(), left.y(), left.z());
    const Eigen::Vector3d upper_left = unit(p.position[kLeftForeArm] - p.position[kLeftArm]);
    const Eigen::Vector3d upper_right = unit(p.position[kRightForeArm] - p.position[kRightArm]);
    EXPECT_LT((upper_left - left).norm(), 1e-5) << "azimuth " << arm.azimuth << " height " << arm.height;
    EXPECT_LT((upper_right - right).norm(), 1e-5) << "azimuth " << arm.azimuth << " height " << arm.height;
    // The elbow angle is the angle between upper arm and forearm, whatever the twist.
    for (auto [shoulder, elbow, wrist] :
         {std::tuple{kLeftArm, kLeftForeArm, kLeftHand}, std::tuple{kRightArm, kRightForeArm, kRightHand}}) {
      const Eigen::Vector3d upper = unit(p.position[elbow] - p.position[shoulder]);
      const Eigen::Vector3d fore = unit(p.position[wrist] - p.position[elbow]);
      EXPECT_NEAR(std::acos(std::clamp(upper.dot(fore), -1.0, 1.0)) / kDeg, arm.elbow_flex, 1e-3);
    }
  }
}

TEST(Postures, ElbowBendsTowardTheFrontOfTheUpperArm) {
  // Arm hanging at the side, no twist: bending the elbow brings the hand forward (+z).
  ArmAngles arm;
  arm.azimuth = 90;
  arm.height = -80;
  arm.elbow_flex = 90;
  Eigen::VectorXd posture = Eigen::VectorXd::Zero(kCmuChannelCount);
  set_arm(posture, Side::kLeft, arm);
  set_arm(posture, Side::kRight, arm);
  const Pose p = pose_of(posture);
  EXPECT_GT(p.position[kLeftHand].z() - p.position[kLeftForeArm].z(), 3.5);
  EXPECT_GT(p.position[kRightHand].z() - p.position[kRightForeArm].z(), 3.5);
}

TEST(Postures, TorsoLeansForwardAndTurnsLeft) {
  Eigen::VectorXd posture = Eigen::VectorXd::Zero(kCmuChannelCount);
  TorsoAngles torso;
  torso.lean = 30;
  set_torso(posture, torso);
  Pose p = pose_of(posture);
  EXPECT_GT(p.position[kNeck1].z(), 1.0);  // the chest moved forward
  posture.setZero();
  torso = {};
  torso.twist = 40;
  set_torso(posture, torso);
  p = pose_of(posture);
  // Turning left (+x is the figure's left) brings the right shoulder forward.
  EXPECT_GT(p.position[kRightArm].z(), p.position[kLeftArm].z() + 2.0);
}

// Hand relative to its own shoulder, x measured outward (toward the arm's own side).
Eigen::Vector3d hand_from_shoulder(const Pose& p, Side side) {
  const bool left = side == Side::kLeft;
  Eigen::Vector3d d = p.position[left ? kLeftHand : kRightHand] - p.position[left ? kLeftArm : kRightArm];
  if (!left) d.x() = -d.x();
  return d;
}

TEST(Postures, NamedPosturesPutTheHandsWhereTheirNamesSay) {
  std::mt19937_64 rng(11);
  for (int draw = 0; draw < 200; ++draw) {
    const double amplitude = draw == 0 ? 0.0 : 1.0;  // the base posture, then variations
    auto hands = [&](PostureKind kind) {
      const Pose p = pose_of(sample_posture(kind, amplitude, rng));
      return std::pair{hand_from_shoulder(p, Side::kLeft), hand_from_shoulder(p, Side::kRight)};
    };
    {  // arms hanging by the sides
      const auto [l, r] = hands(PostureKind::kIdle);
      for (const Eigen::Vector3d& h : {l, r}) {
        EXPECT_LT(h.y(), -7.5);
        EXPECT_LT(std::abs(h.z()), 2.5);
      }
    }
    {  // both hands out in front
      const auto [l, r] = hands(PostureKind::kReach);
      EXPECT_GT(l.z(), 6.0);
      EXPECT_GT(r.z(), 6.0);
    }
    {  // fists in front of the chest, inside the shoulders, at shoulder height
      const auto [l, r] = hands(PostureKind::kGuard);
      for (const Eigen::Vector3d& h : {l, r}) {
        EXPECT_LT(h.x(), -0.5);
        EXPECT_LT(std::abs(h.y()), 1.5);
        EXPECT_GT(h.z(), 2.0);
        EXPECT_LT(h.z(), 4.5);
      }
    }
    {  // right arm straight ahead, left fist still in guard
      const auto [l, r] = hands(PostureKind::kPunchOut);
      EXPECT_GT(r.z(), 8.0);
      EXPECT_LT(l.x(), 0.0);
      EXPECT_LT(l.z(), 4.5);
    }
    {  // right hand raised, out at the side
      const auto [l, r] = hands(PostureKind::kWaveRight);
      EXPECT_GT(r.y(), 1.5);
      EXPECT_GT(r.x(), 3.5);
      EXPECT_LT(l.y(), -7.5);
    }
    {  // right hand raised, across the body: inside its own shoulder
      const auto [l, r] = hands(PostureKind::kWaveLeft);
      EXPECT_GT(r.y(), -0.5);
      EXPECT_LT(r.x(), 1.0);
      EXPECT_LT(l.y(), -7.5);
    }
    {  // right hand in front of the chest
      const auto [l, r] = hands(PostureKind::kCircleFront);
      EXPECT_GT(r.z(), 6.0);
      EXPECT_LT(std::abs(r.y()), 1.5);
      EXPECT_LT(l.y(), -7.5);
    }
  }
}

TEST(Postures, VariationZeroGivesTheBasePosture) {
  for (int k = 0; k <= static_cast<int>(PostureKind::kCircleFront); ++k) {
    std::mt19937_64 a(1), b(2);
    EXPECT_EQ(sample_posture(static_cast<PostureKind>(k), 0.0, a), sample_posture(static_cast<PostureKind>(k), 0.0, b));
    // Only upper-body rotation channels are set.
    std::mt19937_64 c(3);
    const Eigen::VectorXd p = sample_posture(static_cast<PostureKind>(k), 1.0, c);
    EXPECT_EQ(p.head(cmu_rotation_column(kLowerBack)).cwiseAbs().maxCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace mv
