#pragma once
// How much a motion looks like capture, measured the same way on synthesised and captured
// streams: how far the joints turn from one frame to the next, and how much the feet slide
// while they are on the floor.

#include <Eigen/Core>

#include "engine/skeleton/skeleton.hpp"

namespace mv {

struct FrameSteps {
  /// Per step f -> f + stride: RMS over rotation channels of the change, each wrapped to
  /// (-180, 180], degrees. Depends on the channel order: near gimbal lock two channels swing
  /// although the joint hardly turns.
  Eigen::VectorXd channel_rms_deg;
  /// Per step: RMS over the rotating joints of how far each turns (the angle of
  /// R_fᵀ·R_{f+stride} of its local rotation), degrees; the same for any channel order.
  Eigen::VectorXd turn_rms_deg;
  /// Per step: the largest turn of any joint, degrees.
  Eigen::VectorXd max_turn_deg;
};

/// Steps between frames f and f + stride, for f = 0, stride, 2·stride, ...
FrameSteps frame_steps(const Motion& motion, int stride = 1);

struct FootSliding {
  /// Mean horizontal speed of the feet over the frames where they are within 5 % of the
  /// figure's height of the lowest any foot gets, skeleton units per second.
  double speed = 0.0;
  /// The same in figure heights per second (the figure's extent in frame 0).
  double heights_per_s = 0.0;
  /// Foot frames counted (0: no joint named like a foot or toe).
  int contacts = 0;
};

/// Feet are the joints whose names contain "foot" or "toe" (any case), at their End Sites
/// where they have one.
FootSliding foot_sliding(const Motion& motion);

}  // namespace mv
