#pragma once
// Motion synthesis from meta-level behaviors (paper §5). Start with an interpolated
// sample of a component primitive; repeatedly collect append candidates — samples of the
// behavior's components whose first frame lies within the hop threshold of the stream's
// last frame — weight each by the transition probability from the current primitive to
// the candidate's, draw one and append it, until the stream is long enough. The paper stops
// at the first step without a candidate (`strict`); otherwise synthesis goes on as a user
// would expect: the current primitive again (a cyclic action loops), any component of the
// behavior, a primitive of a behavior linked to it by observed transitions, and last any
// primitive of the vocabulary, each within the hop threshold, and last a sample that starts
// within it of an earlier frame of the last piece (cut there, as a motion graph leaves a clip
// mid-way); it stops short only when nothing lies within it. With whole-body curves (body_curves.hpp) every piece also
// carries the whole body and the root's motion, mixed from the exemplars by the same weights.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/synth/body_curves.hpp"
#include "engine/vocab/vocabulary.hpp"

namespace mv {

struct SynthesisOptions {
  /// Output length in frames at `fps`; with several behaviors, split evenly among them.
  int frames = 500;
  /// With several behaviors: frames of each (the total is frames_each × behaviors); 0 =
  /// `frames` split evenly.
  int frames_each = 0;
  /// Output frame rate; each piece is resampled in time to its sample's duration.
  double fps = 30.0;
  std::uint64_t seed = 1;
  /// Behaviors to play, in order, with transitions between them; empty = one drawn at
  /// random (uniformly, from the seed).
  std::vector<int> behaviors;
  /// Primitive to start with (a component of the first behavior); -1 = drawn at random.
  int start_primitive = -1;
  /// Frames over which the posture offset at a seam is blended out (linearly) after the
  /// seam; 0 = off, which appends pieces exactly as the paper does.
  int blend_frames = 0;
  /// The paper's rule: stop at the first step where no component the current primitive has
  /// transitions to starts within the hop threshold.
  bool strict = true;
  /// Hold the feet that are on the floor still, moving the root instead (plant_feet in
  /// motion_quality.hpp), when the stream is written with its whole body.
  bool plant_feet = false;
  HopOptions hop;
  std::string Validate() const;
};

enum class SynthesisStop { reached_length, no_candidates };
std::string to_string(SynthesisStop stop);

/// Why a piece was appended: the first piece, an observed transition within the behavior,
/// the current primitive again, another component of the behavior, a primitive of a behavior
/// linked by observed transitions, the nearest primitive anywhere within the hop threshold,
/// the start of the next behavior of a sequence, or — when nothing starts near the end of the
/// stream — an exemplar entered at a frame near it, or a sample that starts near an earlier
/// frame of the stream, where the stream is then cut.
enum class PieceReason {
  start,
  transition,
  loop,
  within_behavior,
  linked_behavior,
  nearest,
  next_behavior,
  enter_exemplar,
  cut_back
};
std::string to_string(PieceReason reason);

struct SynthesisPiece {
  /// Behavior the piece was drawn for (a linked behavior's, for a detour).
  int behavior = 0;
  int primitive = 0;
  /// The interpolated sample played, or -1 for an exemplar.
  int sample = 0;
  /// The exemplar played (its segment index), or -1 for an interpolated sample. Without
  /// `strict`, exemplars are candidates beside the samples: real motion, whose ends meet the
  /// starts of the segments that followed them in the capture.
  int exemplar = -1;
  /// Output frames [start_frame, end_frame) this piece occupies.
  int start_frame = 0;
  int end_frame = 0;
  /// Hop from the previous piece's last frame (0 for the first piece), degrees RMS.
  double seam_hop_deg = 0.0;
  /// Transition probability from the previous primitive (1 for the first piece).
  double transition_probability = 1.0;
  PieceReason reason = PieceReason::start;
  /// Normalised frame of its exemplar where the piece begins (enter_exemplar), else 0.
  int entry_frame = 0;
};

struct Synthesis {
  /// The behaviors played, in order.
  std::vector<int> behaviors;
  std::vector<SynthesisPiece> pieces;
  /// frames × dofs joint angles (degrees), in the vocabulary's DOF order.
  Eigen::MatrixXd frames;
  /// frames × body.layout.values(): the whole body (body_curves.hpp), when given.
  Eigen::MatrixXd body_frames;
  SynthesisStop stop = SynthesisStop::reached_length;
};

/// Whole-body curves of every segment of the vocabulary's session (segment_body_curves),
/// in the order of the segments the primitives' exemplars index.
struct SynthesisBody {
  BodyLayout layout;
  /// One frame-major row per segment (row-major: each row is read whole).
  using Rows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Rows segments;
};

/// The whole-body curves of one sample of `module` (normalized_frames × body.layout.values()),
/// mixed from its exemplars' curves by the sample's Shepard weights.
Eigen::MatrixXd sample_body_curves(const PrimitiveModule& module, int sample, const SynthesisBody& body);

/// Synthesises from `vocabulary` (its primitives with exemplars and sample weights, behaviors
/// and transitions); samples are mixed from their exemplars as they are drawn.
/// `normalized_frames` is the sample length the vocabulary was built with.
/// `body`, when given, holds the whole-body curves of the segments (Synthesis::body_frames).
/// Throws std::invalid_argument for bad options or a behavior/primitive out of range.
Synthesis synthesize(const Vocabulary& vocabulary, int normalized_frames, const SynthesisOptions& options,
                     const SynthesisBody* body = nullptr);

}  // namespace mv
