#include "engine/generator/postures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/generator/cmu_skeleton.hpp"
#include "engine/numeric/random.hpp"

namespace mv {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

void set_rotation(Eigen::VectorXd& posture, int joint, double z, double y, double x) {
  const int c = cmu_rotation_column(joint);
  posture[c] = z;
  posture[c + 1] = y;
  posture[c + 2] = x;
}

ArmAngles vary(const ArmAngles& base, const ArmAngles& range, double scale, std::mt19937_64& rng) {
  ArmAngles a;
  a.azimuth = base.azimuth + scale * range.azimuth * uniform_symmetric(rng);
  a.height = base.height + scale * range.height * uniform_symmetric(rng);
  a.twist = base.twist + scale * range.twist * uniform_symmetric(rng);
  a.elbow_flex = base.elbow_flex + scale * range.elbow_flex * uniform_symmetric(rng);
  a.wrist_flex = base.wrist_flex + scale * range.wrist_flex * uniform_symmetric(rng);
  a.clavicle_raise = base.clavicle_raise + scale * range.clavicle_raise * uniform_symmetric(rng);
  a.clavicle_forward = base.clavicle_forward + scale * range.clavicle_forward * uniform_symmetric(rng);
  return a;
}

TorsoAngles vary(const TorsoAngles& base, const TorsoAngles& range, double scale, std::mt19937_64& rng) {
  TorsoAngles t;
  t.lean = base.lean + scale * range.lean * uniform_symmetric(rng);
  t.twist = base.twist + scale * range.twist * uniform_symmetric(rng);
  t.bend = base.bend + scale * range.bend * uniform_symmetric(rng);
  t.head_pitch = base.head_pitch + scale * range.head_pitch * uniform_symmetric(rng);
  t.head_turn = base.head_turn + scale * range.head_turn * uniform_symmetric(rng);
  return t;
}

// A posture family: base angles and the half-ranges of their variation.
struct Family {
  ArmAngles left, left_range;
  ArmAngles right, right_range;
  TorsoAngles torso, torso_range;
  // Two-arm reach: the right arm takes the left arm's draw (mirrored, both hands go to one
  // target), then `right_range` adds a small asymmetry of its own.
  bool mirrored_target = false;
};

// {azimuth, height, twist, elbow_flex, wrist_flex, clavicle_raise, clavicle_forward}
// {lean, twist, bend, head_pitch, head_turn}
const ArmAngles kHang{80, -75, 0, 15, 5, 0, 0};
const ArmAngles kHangRange{6, 4, 5, 6, 5, 1, 1};
// Fists in front of the chin: upper arm down and forward, elbow bent, twisted inward.
const ArmAngles kGuardArm{12, -22, 25, 145, 10, 4, 8};
const ArmAngles kGuardRange{5, 5, 8, 6, 8, 1, 2};

// Rows: left arm, its half-ranges; right arm, its half-ranges; torso, its half-ranges.
// clang-format off
Family family(PostureKind kind) {
  switch (kind) {
    case PostureKind::kIdle:
      return {kHang, kHangRange,
              kHang, kHangRange,
              {2, 0, 0, 0, 0}, {1.5, 2, 1, 3, 5}};
    case PostureKind::kReach:
      // Hands to a target in front: from waist height (height -35) to above the head (35),
      // from in front of the chest (azimuth 6) to wide (30); arms nearly straight.
      return {{18, 0, 0, 12, 0, 3, 6}, {12, 35, 10, 8, 10, 2, 3},
              {0, 0, 0, 0, 0, 0, 0}, {3, 3, 5, 4, 5, 1, 1},
              {6, 0, 0, -5, 0}, {5, 3, 2, 6, 5},
              true};
    case PostureKind::kGuard:
      return {kGuardArm, kGuardRange,
              kGuardArm, kGuardRange,
              {6, 0, 0, 5, 0}, {2, 3, 1, 3, 3}};
    case PostureKind::kPunchOut:
      // Right arm straight ahead at shoulder height, chest turned left into the punch,
      // the left fist stays up in guard.
      return {kGuardArm, kGuardRange,
              {22, 0, -10, 6, 0, 3, 15}, {5, 10, 10, 5, 5, 1, 4},
              {8, 15, 0, 5, 0}, {2, 5, 2, 3, 3}};
    case PostureKind::kWaveRight:
      // Right upper arm out to the side a little below the horizontal, forearm up.
      return {kHang, kHangRange,
              {75, -10, -80, 100, 0, 8, 0}, {8, 8, 8, 10, 10, 2, 2},
              {1, 0, 3, 0, 0}, {1, 2, 2, 3, 5}};
    case PostureKind::kWaveLeft:
      // Right upper arm swung across the chest, forearm still up: the hand passes the face.
      return {kHang, kHangRange,
              {8, -2, -60, 135, 0, 6, 12}, {4, 8, 10, 8, 10, 2, 3},
              {3, 12, -3, 0, 0}, {1, 4, 2, 3, 5}};
    case PostureKind::kCircleFront:
      // Right hand in front of the chest at shoulder height, elbow bent.
      return {kHang, kHangRange,
              {40, -25, -40, 80, 0, 2, 6}, {6, 6, 8, 8, 6, 1, 2},
              {3, 4, 0, 5, 0}, {1, 2, 1, 3, 3}};
  }
  throw std::invalid_argument("unknown PostureKind");
}
// clang-format on

}  // namespace

void set_arm(Eigen::VectorXd& posture, Side side, const ArmAngles& arm) {
  // Upper-arm direction in the left arm's frame (bone along +x in the rest pose). With the
  // channel order Zrotation Yrotation Xrotation, R = Rz(z) Ry(y) Rx(x) sends +x to
  // (cos z cos y, sin z cos y, -sin y): z = atan2(d_y, d_x), y = -asin(d_z), and x twists
  // the bone about itself.
  // Clamped away from the poles of the Euler decomposition (d_x = 0).
  const double az = std::clamp(arm.azimuth, 3.0, 177.0) * kDegree;
  const double h = std::clamp(arm.height, -87.0, 87.0) * kDegree;
  const double dx = std::sin(az) * std::cos(h);
  const double dy = std::sin(h);
  const double dz = std::cos(az) * std::cos(h);
  const double z = std::atan2(dy, dx) / kDegree;
  const double y = -std::asin(dz) / kDegree;
  // The right arm is the mirror image: M R M with M = diag(-1, 1, 1) turns Rz(a) into
  // Rz(-a) and Ry(b) into Ry(-b) and keeps Rx(c); the bones point along -x instead of +x.
  const double m = side == Side::kLeft ? 1.0 : -1.0;
  const bool left = side == Side::kLeft;
  set_rotation(posture, left ? kLeftShoulder : kRightShoulder, m * arm.clavicle_raise, -m * arm.clavicle_forward, 0);
  set_rotation(posture, left ? kLeftArm : kRightArm, m * z, m * y, arm.twist);
  // Elbow flexion about the forearm's local y axis, bending the forearm toward the front
  // of the upper arm (Ry(-θ) sends +x toward +z).
  set_rotation(posture, left ? kLeftForeArm : kRightForeArm, 0, -m * arm.elbow_flex, 0);
  set_rotation(posture, left ? kLeftHand : kRightHand, -m * arm.wrist_flex, 0, 0);
}

void set_torso(Eigen::VectorXd& posture, const TorsoAngles& t) {
  // Spine bones point along +y: Rx(+) leans them forward (+z), Ry(+) turns the chest's
  // front (+z) toward the figure's left (+x), Rz(+) tilts them toward +x.
  const double share[3] = {0.4, 0.3, 0.3};
  const int joints[3] = {kLowerBack, kSpine, kSpine1};
  for (int i = 0; i < 3; ++i)
    set_rotation(posture, joints[i], share[i] * t.bend, share[i] * t.twist, share[i] * t.lean);
  set_rotation(posture, kNeck1, 0, 0.5 * t.head_turn, 0.5 * t.head_pitch);
  set_rotation(posture, kHead, 0, 0.5 * t.head_turn, 0.5 * t.head_pitch);
}

std::string_view to_string(PostureKind kind) {
  switch (kind) {
    case PostureKind::kIdle:
      return "idle";
    case PostureKind::kReach:
      return "reach";
    case PostureKind::kGuard:
      return "guard";
    case PostureKind::kPunchOut:
      return "punch_out";
    case PostureKind::kWaveRight:
      return "wave_right";
    case PostureKind::kWaveLeft:
      return "wave_left";
    case PostureKind::kCircleFront:
      return "circle_front";
  }
  return "unknown";
}

Eigen::VectorXd sample_posture(PostureKind kind, double amplitude_variation, std::mt19937_64& rng) {
  const Family f = family(kind);
  Eigen::VectorXd posture = Eigen::VectorXd::Zero(kCmuChannelCount);
  const ArmAngles left = vary(f.left, f.left_range, amplitude_variation, rng);
  const ArmAngles right = f.mirrored_target ? vary(left, f.right_range, amplitude_variation, rng)
                                            : vary(f.right, f.right_range, amplitude_variation, rng);
  set_arm(posture, Side::kLeft, left);
  set_arm(posture, Side::kRight, right);
  set_torso(posture, vary(f.torso, f.torso_range, amplitude_variation, rng));
  return posture;
}

}  // namespace mv
