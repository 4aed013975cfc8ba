#pragma once
// How much a motion looks like capture, measured the same way on synthesised and captured
// streams: how far the joints turn from one frame to the next, and how much the feet slide
// while they are on the floor; and the fix for the sliding, planting the feet.

#include <Eigen/Core>
#include <vector>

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

/// The feet of a motion and when they are on the floor.
struct FootContacts {
  /// Joints whose names contain "foot" or "toe" (any case).
  std::vector<int> feet;
  /// frames × 3·feet: where each foot is (its End Site where it has one), x y z.
  Eigen::MatrixXd positions;
  /// (frames − 1) × feet: the foot is within 5 % of the figure's height of the lowest any
  /// foot gets, in both frames of the step.
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> on_floor;
  /// The figure's rest-pose height (body_height), skeleton units.
  double figure_height = 0.0;
};

FootContacts foot_contacts(const Motion& motion);

struct FootSliding {
  /// Mean horizontal speed of the feet over the frames where they are within 5 % of the
  /// figure's height of the lowest any foot gets, skeleton units per second.
  double speed = 0.0;
  /// The same in figure heights per second (body_height).
  double heights_per_s = 0.0;
  /// Foot frames counted (0: no joint named like a foot or toe).
  int contacts = 0;
};

/// Over foot_contacts' steps on the floor.
FootSliding foot_sliding(const Motion& motion);

/// Moves the root horizontally, frame by frame, by the opposite of what the feet on the
/// floor would slide, so that a planted foot stays put and the body travels by its stance as
/// a walker does. Leaves the motion as it is when the root has no X and Z position channels
/// or no joint is named like a foot.
void plant_feet(Motion& motion);

}  // namespace mv
