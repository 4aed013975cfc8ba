#pragma once
// The whole body of a capture as curves that can be mixed across exemplars and played back
// anywhere: every joint's channels except the root's, and the root split into what does not
// depend on where the body stands or faces (height, tilt) and how it moves (horizontal
// velocity in its heading frame, turning rate). Synthesis mixes exemplars' curves with the
// samples' Shepard weights and integrates the root, so that a walk moves forward and a turn
// turns, and the body is as upright as in the capture. Y is up, as in every convention here.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/segment/segmentation.hpp"
#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// Which columns of a skeleton's frames the curves carry, and where the root's values are.
struct BodyLayout {
  /// Frame columns carried as they are: position channels of joints other than the root, and
  /// the rotation channels of joints that turn about one or two axes (hinges: mixing their
  /// angles is mixing their rotations), in column order.
  std::vector<int> channels;
  /// Per entry of `channels`: 1 for a rotation channel (degrees, mixed unwrapped).
  std::vector<std::uint8_t> is_angle;
  /// Joints (other than a travelling root) with three rotation channels: each is carried as
  /// its local rotation, a unit quaternion (w, x, y, z), since mixing or blending Euler angles
  /// near gimbal lock or across the two solutions of a rotation is no rotation in between.
  std::vector<int> joints;
  /// False when the root lacks three rotation channels or has no position channels: its
  /// channels are then carried like any other joint's and the body does not travel.
  bool root_travels = false;

  /// Values per frame: the channels, four per joint, then (root_travels) height, tilt as a
  /// unit quaternion (w, x, y, z), heading-frame velocity (x, z, units/s) and turning rate
  /// (degrees/s).
  int values() const { return height() + (root_travels ? 8 : 0); }
  int rotation(std::size_t j) const { return static_cast<int>(channels.size() + 4 * j); }
  int height() const { return static_cast<int>(channels.size() + 4 * joints.size()); }
  int tilt() const { return height() + 1; }
  int velocity() const { return height() + 5; }
  int turn_rate() const { return height() + 7; }
  /// First columns of every quaternion (the joints', then the tilt).
  std::vector<int> quaternions() const;
};

BodyLayout body_layout(const Skeleton& skeleton);

/// frames × layout.values(): the stream's curves. Rotation channels are unwrapped over the
/// stream; the tilt is R_y(heading)ᵀ·R_root with the heading the yaw of the root's z axis;
/// every quaternion's sign is kept continuous; velocity and turning rate are forward
/// differences.
Eigen::MatrixXd body_curves(const Motion& motion, const BodyLayout& layout);

/// Each segment's curves resampled to `normalized_frames` as the segment vectors are
/// (normalize_segments), one frame-major row per segment, with every rotation channel moved
/// by whole turns so that its mean over the segment lies in (-180, 180], and every
/// quaternion's sign chosen to agree with the stream's average rotation (taken with w >= 0):
/// exemplars then mix the same angles and rotations even when the stream left them turns or
/// signs apart.
Eigen::MatrixXf segment_body_curves(const Eigen::MatrixXd& curves, const BodyLayout& layout,
                                    const std::vector<Segment>& segments, int normalized_frames);

/// `skeleton` with the root's rotation channels turned into the order Y X Z (heading first),
/// in the same columns: an upright body turning about the vertical never reaches the gimbal
/// lock that orders with Y in the middle (CMU BVH's Z Y X, ASF's X Y Z) reach at a quarter
/// turn, where two channels swing although the body hardly moves. Unchanged unless the root
/// travels (body_layout).
Skeleton with_heading_first(const Skeleton& skeleton);

/// Frames of `skeleton` from curves (frames × layout.values()) at `fps`: the channels as
/// given, the joints' rotations in their channel orders (each frame's Euler solution nearest
/// the frame before); with a travelling root, its heading and horizontal position integrated from the
/// turning rate and velocity (starting at the origin, facing +z), its height and tilt
/// taken as they are. Rotations of the root are written in its channel order.
FrameMatrix play_body_curves(const Skeleton& skeleton, const BodyLayout& layout, const Eigen::MatrixXd& curves,
                             double fps);

}  // namespace mv
