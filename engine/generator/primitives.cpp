#include "engine/generator/primitives.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/generator/cmu_skeleton.hpp"
#include "engine/numeric/random.hpp"

namespace mv {
namespace {

using P = PrimitiveKind;
using Q = PostureKind;
using T = TimeProfile;

// Durations: point-to-point arm movements of 0.5-1 s, a punch's strike about 0.3 s (its
// return slower), a hand circle about 1 s.
const std::array<PrimitiveSpec, kPrimitiveKindCount> kPrimitives = {{
    {P::kHold, Q::kIdle, Q::kIdle, 0.8, T::kMinimumJerk, true},
    {P::kReachOut, Q::kIdle, Q::kReach, 0.9, T::kMinimumJerk, false},
    {P::kReachReturn, Q::kReach, Q::kIdle, 0.9, T::kMinimumJerk, false},
    {P::kGuardUp, Q::kIdle, Q::kGuard, 0.6, T::kMinimumJerk, false},
    {P::kPunch, Q::kGuard, Q::kPunchOut, 0.3, T::kMinimumJerk, false},
    {P::kPunchReturn, Q::kPunchOut, Q::kGuard, 0.45, T::kMinimumJerk, false},
    {P::kGuardDown, Q::kGuard, Q::kIdle, 0.6, T::kMinimumJerk, false},
    {P::kWaveRaise, Q::kIdle, Q::kWaveRight, 0.6, T::kMinimumJerk, false},
    {P::kWaveAcross, Q::kWaveRight, Q::kWaveLeft, 0.55, T::kMinimumJerk, false},
    {P::kWaveBack, Q::kWaveLeft, Q::kWaveRight, 0.55, T::kMinimumJerk, false},
    {P::kWaveLower, Q::kWaveRight, Q::kIdle, 0.6, T::kMinimumJerk, false},
    {P::kCircleRaise, Q::kIdle, Q::kCircleFront, 0.6, T::kMinimumJerk, false},
    {P::kCircle, Q::kCircleFront, Q::kCircleFront, 1.0, T::kConstant, true},
    {P::kCircleLower, Q::kCircleFront, Q::kIdle, 0.6, T::kMinimumJerk, false},
}};

const std::array<BehaviorSpec, kBehaviorKindCount> kBehaviors = {{
    {BehaviorKind::kIdle, {}, {P::kHold}, 1, 1, {}},
    {BehaviorKind::kReaching, {}, {P::kReachOut, P::kReachReturn}, 2, 6, {}},
    {BehaviorKind::kPunching, {P::kGuardUp}, {P::kPunch, P::kPunchReturn}, 2, 6, {P::kGuardDown}},
    {BehaviorKind::kWaving, {P::kWaveRaise}, {P::kWaveAcross, P::kWaveBack}, 2, 5, {P::kWaveLower}},
    {BehaviorKind::kCircling, {P::kCircleRaise}, {P::kCircle}, 2, 6, {P::kCircleLower}},
}};

constexpr std::array<std::string_view, kPrimitiveKindCount> kPrimitiveNames = {
    "hold",       "reach_out",   "reach_return", "guard_up",   "punch",        "punch_return", "guard_down",
    "wave_raise", "wave_across", "wave_back",    "wave_lower", "circle_raise", "circle",       "circle_lower"};
constexpr std::array<std::string_view, kBehaviorKindCount> kBehaviorNames = {"idle", "reaching", "punching", "waving",
                                                                             "circling"};

// Path bumps: each moving channel deviates from the straight joint-space line by up to this
// fraction of its own travel (times the amplitude variation), so no two performances take
// quite the same path.
constexpr double kBumpFraction = 0.15;
// Circle radius range, degrees of upper-arm rotation.
constexpr double kLoopRadiusDeg = 16.0;
constexpr double kLoopRadiusRange = 4.0;
// Share of the way a hold (or a circle's end) drifts toward a new draw of its posture.
constexpr double kDrift = 0.2;

}  // namespace

std::string_view to_string(PrimitiveKind kind) { return kPrimitiveNames.at(static_cast<std::size_t>(kind)); }
std::string_view to_string(BehaviorKind kind) { return kBehaviorNames.at(static_cast<std::size_t>(kind)); }

std::optional<PrimitiveKind> primitive_kind_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kPrimitiveNames.size(); ++i) {
    if (kPrimitiveNames[i] == name) return static_cast<PrimitiveKind>(i);
  }
  return std::nullopt;
}

std::optional<BehaviorKind> behavior_kind_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kBehaviorNames.size(); ++i) {
    if (kBehaviorNames[i] == name) return static_cast<BehaviorKind>(i);
  }
  return std::nullopt;
}

const PrimitiveSpec& primitive_spec(PrimitiveKind kind) { return kPrimitives.at(static_cast<std::size_t>(kind)); }
const BehaviorSpec& behavior_spec(BehaviorKind kind) { return kBehaviors.at(static_cast<std::size_t>(kind)); }

double minimum_jerk(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }

PrimitiveInstance perform_primitive(PrimitiveKind kind, const Eigen::VectorXd& start,
                                    const PrimitiveVariation& variation, std::mt19937_64& rng) {
  if (start.size() != kCmuChannelCount) {
    throw std::invalid_argument("perform_primitive: start posture has " + std::to_string(start.size()) +
                                " channels; expected " + std::to_string(kCmuChannelCount));
  }
  const PrimitiveSpec& spec = primitive_spec(kind);
  PrimitiveInstance out;
  out.kind = kind;
  out.start = start;
  out.profile = spec.profile;
  out.duration_s = spec.duration_s * (1.0 + variation.speed * uniform_symmetric(rng));
  const Eigen::VectorXd target = sample_posture(spec.to, variation.amplitude, rng);
  out.end = spec.returns_to_start ? Eigen::VectorXd(start + kDrift * (target - start)) : target;
  out.bump = Eigen::VectorXd::Zero(kCmuChannelCount);
  if (!spec.returns_to_start) {
    for (int c = 0; c < kCmuChannelCount; ++c) {
      out.bump[c] = kBumpFraction * variation.amplitude * std::abs(out.end[c] - out.start[c]) * uniform_symmetric(rng);
    }
  }
  if (kind == PrimitiveKind::kCircle) {
    out.loop_radius_deg = kLoopRadiusDeg + variation.amplitude * kLoopRadiusRange * uniform_symmetric(rng);
  }
  return out;
}

Eigen::VectorXd primitive_posture(const PrimitiveInstance& instance, double u) {
  Eigen::VectorXd q(instance.start.size());
  primitive_posture(instance, u, q);
  return q;
}

void primitive_posture(const PrimitiveInstance& instance, double u, Eigen::Ref<Eigen::VectorXd> q) {
  const double s = instance.profile == TimeProfile::kMinimumJerk ? minimum_jerk(u) : u;
  const double bump = std::sin(std::numbers::pi * s);
  q = instance.start + s * (instance.end - instance.start) + (bump * bump) * instance.bump;
  if (instance.loop_radius_deg > 0) {
    // The right upper arm's first two Euler angles trace a loop that starts and ends at 0:
    // the elbow, and with it the hand, circles in front of the body.
    const double phase = 2.0 * std::numbers::pi * s;
    const int arm = cmu_rotation_column(kRightArm);
    q[arm] += instance.loop_radius_deg * std::sin(phase);
    q[arm + 1] += instance.loop_radius_deg * (1.0 - std::cos(phase));
  }
}

}  // namespace mv
