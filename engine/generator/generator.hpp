#pragma once
// A motion generator with ground truth: upper-body motion of a CMU subject made of known
// primitives strung together by known behaviors, for quality tests (is a derived
// vocabulary the one the motion was made of?) and for benchmarks at any scale.
//
// Figure. cmu_skeleton(): the MotionBuilder-style 31-joint CMU hierarchy (root `Hips`,
// offsets of CMU subject 13), which the built-in `motionbuilder` skeleton profile
// recognises. The subject stands (root and legs carry only sway and noise); the arms,
// torso and head perform.
//
// Primitives (primitives.hpp): parameterised joint-angle trajectories between named
// postures (postures.hpp): idle (arms hanging), reach (both hands to a target in front),
// guard (fists at the chin), punch_out (right arm straight ahead), wave_right / wave_left
// (right forearm up, hand beside / across the face), circle_front (right hand in front).
//
//   hold          idle → idle           0.8 s   drift
//   reach_out     idle → reach          0.9 s   target height and width vary widely
//   reach_return  reach → idle          0.9 s
//   guard_up      idle → guard          0.6 s
//   punch         guard → punch_out     0.3 s   fast out
//   punch_return  punch_out → guard     0.45 s
//   guard_down    guard → idle          0.6 s
//   wave_raise    idle → wave_right     0.6 s
//   wave_across   wave_right → wave_left 0.55 s across the body
//   wave_back     wave_left → wave_right 0.55 s
//   wave_lower    wave_right → idle     0.6 s
//   circle_raise  idle → circle_front   0.6 s
//   circle        circle_front → circle_front 1.0 s  the hand draws a loop
//   circle_lower  circle_front → idle   0.6 s
//
// A performance starts at the previous performance's end posture (no jump), ends at a fresh
// draw of its end posture (every angle of the posture varies within documented ranges times
// `amplitude_variation`), follows a minimum-jerk time profile (circles: constant speed)
// along the joint-space line bent by a random bump (up to 15 % of each channel's travel),
// and lasts its duration times a factor in [1 − speed_variation, 1 + speed_variation].
// Smooth noise (Catmull-Rom through random knots every `noise_period_s`, knot standard
// deviation `noise_deg`) is added to every channel of the finished stream.
//
// Behaviors: idle = hold; reaching = (reach_out reach_return) × 2..6; punching = guard_up
// (punch punch_return) × 2..6 guard_down; waving = wave_raise (wave_across wave_back) × 2..5
// wave_lower; circling = circle_raise circle × 2..6 circle_lower. A stream is a random
// sequence of behaviors from `behaviors` (never the same one twice in a row when there is a
// choice), each followed by an idle hold with probability `hold_probability`, until the
// stream is at least `minutes_per_stream` long; it starts and ends in the idle posture.
//
// Ground truth: per stream, the frame range [start, end) of every performed primitive with
// its primitive and behavior; the ranges tile the stream (the last one also holds the
// stream's final frame, the end posture of the last primitive).
//
// Determinism: stream t of session s draws from mt19937_64(derived_seed(derived_seed(seed,
// s), t)) through the portable helpers of engine/numeric/random.hpp, so a stream does not
// depend on the other streams, on the thread count or on the standard library.
//
// docs/generator.md has the tables, the CLI (`motionvocab generate`) and what the quality
// tests measure on generated sessions.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/generator/primitives.hpp"
#include "engine/skeleton/skeleton.hpp"

namespace mv {

struct GeneratorOptions {
  /// Sessions to generate; >= 1.
  int sessions = 1;
  /// Streams per session; >= 1. The streams of a session share the subject, not the motion.
  int streams_per_session = 1;
  /// Length of each stream, minutes; > 0. The last behavior is finished, so a stream is a
  /// little longer (by at most one behavior, a few seconds).
  double minutes_per_stream = 1.0;
  /// Frames per second; 10..1000. 120 = CMU capture rate; 30 = the paper's streams.
  double fps = 120.0;
  std::uint64_t seed = 1;
  /// Standard deviation of the noise knots, degrees (root position: the same number in
  /// tenths of a skeleton unit); >= 0. 0.5 degrees ≈ a calm performer's tremor plus
  /// marker noise; the legs and root get a third of it.
  double noise_deg = 0.5;
  /// Spacing of the noise knots, seconds; > 0. Noise faster than this is not generated
  /// (capture systems low-pass filter it too).
  double noise_period_s = 0.25;
  /// Scales the posture variation ranges and the path bumps; 0..2 (0 = every performance
  /// of a primitive identical up to noise and speed, 1 = the documented ranges).
  double amplitude_variation = 1.0;
  /// Duration factor range: each performance lasts its duration × U[1 − v, 1 + v]; 0..0.9.
  double speed_variation = 0.25;
  /// Chance that an idle hold follows a behavior; 0..1.
  double hold_probability = 0.5;
  /// Behaviors a stream is made of (idle holds come from hold_probability); non-empty,
  /// without kIdle, no repeats. The default is all four. {kReaching} with hold_probability
  /// 0 gives the paper's second stream: reach out, return to idle, again and again.
  std::vector<BehaviorKind> behaviors = {BehaviorKind::kReaching, BehaviorKind::kPunching, BehaviorKind::kWaving,
                                         BehaviorKind::kCircling};

  /// Empty when valid, else "field = value; violated: condition".
  std::string Validate() const;
};

/// One performed primitive of a stream: frames [start, end), 0-based, half-open.
struct GroundTruthRange {
  int start = 0;
  int end = 0;
  PrimitiveKind primitive = PrimitiveKind::kHold;
  BehaviorKind behavior = BehaviorKind::kIdle;
  /// Which performance of a behavior this primitive belongs to: 0, 1, 2, ... in stream order.
  int behavior_instance = 0;
};

struct GeneratedStream {
  /// "session_01", "stream_01" ... (session_name / stream_name).
  std::string session;
  std::string stream;
  Motion motion;
  /// Tiles [0, motion.frame_count()) in order.
  std::vector<GroundTruthRange> ranges;
};

/// "session_01": 1-based, zero-padded to the width of `count` (at least 2 digits), so the
/// names sort in order.
std::string session_name(int index, int count);
/// "stream_01", likewise.
std::string stream_name(int index, int count);

/// Stream `stream` of session `session` (0-based). Throws std::invalid_argument on invalid
/// options or indices.
GeneratedStream generate_stream(const GeneratorOptions& options, int session, int stream);

/// Every stream of session `session`, in order (parallel over streams, deterministic).
std::vector<GeneratedStream> generate_session(const GeneratorOptions& options, int session);

}  // namespace mv
