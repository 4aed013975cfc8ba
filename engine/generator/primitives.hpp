#pragma once
// The generator's known primitives (parameterised joint-angle trajectories between
// postures) and known behaviors (grammars of primitives). See generator.hpp for the whole
// picture and docs/generator.md for the tables.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <random>
#include <string_view>
#include <vector>

#include "engine/generator/postures.hpp"

namespace mv {

enum class PrimitiveKind {
  kHold,         ///< idle → idle: standing still, a slow drift of the posture.
  kReachOut,     ///< idle → reach: both hands out to a target in front.
  kReachReturn,  ///< reach → idle: "return to idle".
  kGuardUp,      ///< idle → guard: fists up.
  kPunch,        ///< guard → punch_out: right arm punched out, fast.
  kPunchReturn,  ///< punch_out → guard.
  kGuardDown,    ///< guard → idle.
  kWaveRaise,    ///< idle → wave_right: right arm raised, forearm up.
  kWaveAcross,   ///< wave_right → wave_left: the hand sweeps across the body.
  kWaveBack,     ///< wave_left → wave_right: and back.
  kWaveLower,    ///< wave_right → idle.
  kCircleRaise,  ///< idle → circle_front.
  kCircle,       ///< circle_front → circle_front: the right hand draws one loop.
  kCircleLower,  ///< circle_front → idle.
};
inline constexpr int kPrimitiveKindCount = 14;

enum class BehaviorKind {
  kIdle,      ///< hold
  kReaching,  ///< (reach_out reach_return) × 2..6
  kPunching,  ///< guard_up (punch punch_return) × 2..6 guard_down
  kWaving,    ///< wave_raise (wave_across wave_back) × 2..5 wave_lower
  kCircling,  ///< circle_raise circle × 2..6 circle_lower
};
inline constexpr int kBehaviorKindCount = 5;

/// Lower-case names ("reach_out", "punching"); round-trip with the *_from_string parsers.
std::string_view to_string(PrimitiveKind kind);
std::string_view to_string(BehaviorKind kind);
std::optional<PrimitiveKind> primitive_kind_from_string(std::string_view name);
std::optional<BehaviorKind> behavior_kind_from_string(std::string_view name);

/// How a primitive moves from its start posture to its end posture.
enum class TimeProfile {
  /// Minimum-jerk progress σ(u) = 10u³ − 15u⁴ + 6u⁵ (Flash & Hogan 1985): starts and
  /// ends at rest, like a human point-to-point movement.
  kMinimumJerk,
  /// Constant progress u, for loops performed one after another without stopping.
  kConstant,
};

struct PrimitiveSpec {
  PrimitiveKind kind;
  PostureKind from;
  PostureKind to;
  /// Duration at speed variation 0, seconds.
  double duration_s;
  TimeProfile profile;
  /// The end posture is a new draw of `to` (false), or the start posture drifted a fifth of
  /// the way toward a new draw (true: hold and circle, which end where they start).
  bool returns_to_start;
};

/// The table of primitives (durations, postures, profiles), indexed by PrimitiveKind.
const PrimitiveSpec& primitive_spec(PrimitiveKind kind);

struct BehaviorSpec {
  BehaviorKind kind;
  /// Performed once at the start, from the idle posture.
  std::vector<PrimitiveKind> entry;
  /// Performed min_cycles..max_cycles times (uniform).
  std::vector<PrimitiveKind> cycle;
  int min_cycles;
  int max_cycles;
  /// Performed once at the end, ending in the idle posture.
  std::vector<PrimitiveKind> exit;
};

const BehaviorSpec& behavior_spec(BehaviorKind kind);

/// One performance of a primitive, ready to be sampled: start and end postures (channel
/// vectors of kCmuChannelCount values), the path's deviation from the straight line in
/// joint space, and the loop of a circle.
struct PrimitiveInstance {
  PrimitiveKind kind = PrimitiveKind::kHold;
  Eigen::VectorXd start;
  Eigen::VectorXd end;
  /// Added as bump · sin²(π σ): bends the path without moving its ends (zero slope there).
  Eigen::VectorXd bump;
  /// Circle radius, degrees (0 for every other primitive).
  double loop_radius_deg = 0.0;
  TimeProfile profile = TimeProfile::kMinimumJerk;
  double duration_s = 0.0;
};

struct PrimitiveVariation {
  /// Scales every posture's variation ranges and the path bumps (0 = identical performances).
  double amplitude = 1.0;
  /// Duration factor drawn uniformly in [1 − speed, 1 + speed].
  double speed = 0.25;
};

/// A performance of `kind` starting at `start` (the previous primitive's end posture, so
/// consecutive primitives join without a jump).
PrimitiveInstance perform_primitive(PrimitiveKind kind, const Eigen::VectorXd& start,
                                    const PrimitiveVariation& variation, std::mt19937_64& rng);

/// The posture at progress u ∈ [0, 1] (u = elapsed / duration): start at u = 0, end at u = 1.
Eigen::VectorXd primitive_posture(const PrimitiveInstance& instance, double u);
/// The same into `out` (kCmuChannelCount values), without allocating.
void primitive_posture(const PrimitiveInstance& instance, double u, Eigen::Ref<Eigen::VectorXd> out);

/// Minimum-jerk progress 10u³ − 15u⁴ + 6u⁵.
double minimum_jerk(double u);

}  // namespace mv
