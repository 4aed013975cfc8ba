#pragma once
// Motion synthesis from a meta-level behavior (paper §5). Start with an interpolated
// sample of a component primitive; repeatedly collect append candidates — samples of the
// behavior's components whose first frame lies within the hop threshold of the stream's
// last frame — weight each by the transition probability from the current primitive to
// the candidate's, draw one and append it, until the stream is long enough or no
// candidate remains.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/vocab/vocabulary.hpp"

namespace mv {

struct SynthesisOptions {
  /// Output length in frames at `fps`.
  int frames = 500;
  /// Output frame rate; each piece is resampled in time to its sample's duration.
  double fps = 30.0;
  std::uint64_t seed = 1;
  /// Behavior to synthesise; -1 = drawn at random (uniformly, from the seed).
  int behavior = -1;
  /// Primitive to start with (must be a component); -1 = drawn at random.
  int start_primitive = -1;
  /// Frames over which the posture offset at a seam is blended out (linearly) after the
  /// seam; 0 = off, which appends pieces exactly as the paper does.
  int blend_frames = 0;
  HopOptions hop;
  std::string Validate() const;
};

enum class SynthesisStop { reached_length, no_candidates };
std::string to_string(SynthesisStop stop);

struct SynthesisPiece {
  int primitive = 0;
  int sample = 0;
  /// Output frames [start_frame, end_frame) this piece occupies.
  int start_frame = 0;
  int end_frame = 0;
  /// Hop from the previous piece's last frame (0 for the first piece), degrees RMS.
  double seam_hop_deg = 0.0;
  /// Transition probability that admitted this piece (1 for the first piece).
  double transition_probability = 1.0;
};

struct Synthesis {
  int behavior = 0;
  std::vector<SynthesisPiece> pieces;
  /// frames × dofs joint angles (degrees), in the vocabulary's DOF order.
  Eigen::MatrixXd frames;
  SynthesisStop stop = SynthesisStop::reached_length;
};

/// Synthesises from `vocabulary` (its primitives with exemplars and sample weights, behaviors
/// and transitions); samples are mixed from their exemplars as they are drawn.
/// `normalized_frames` is the sample length the vocabulary was built with.
/// Throws std::invalid_argument for bad options or a behavior/primitive out of range.
Synthesis synthesize(const Vocabulary& vocabulary, int normalized_frames, const SynthesisOptions& options);

}  // namespace mv
