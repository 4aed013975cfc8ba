#pragma once
// Forward kinematics: world poses of every joint from one frame row, honouring each
// joint's channel order and fixed axis. The Skeleton is the model; Pose is the
// per-thread workspace (Pinocchio's model/data split), reused across frames.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// World pose of every joint for one frame. Sized by `forward_kinematics`.
struct Pose {
  /// Global orientation G_j of each joint's frame.
  std::vector<Eigen::Matrix3d> rotation;
  /// World position of each joint, skeleton units.
  std::vector<Eigen::Vector3d> position;
  /// World position of each joint's End Site (equal to `position` when it has none).
  std::vector<Eigen::Vector3d> end_site;
};

/// Rotation of one joint's channels composed in listed order (degrees), without the axis.
Eigen::Matrix3d channel_rotation(const Joint& joint, std::span<const float> frame);

/// Local rotation C * R(channels) * C^T of a joint.
Eigen::Matrix3d local_rotation(const Joint& joint, std::span<const float> frame);

/// World poses for one frame row (`frame.size()` must equal `skeleton.channel_count()`).
/// Local translation = offset + position channels; world p_j = p_parent + G_parent * local.
void forward_kinematics(const Skeleton& skeleton, std::span<const float> frame, Pose& pose);

/// The joints whose poses `targets` depend on: the targets and all their ancestors, in
/// skeleton order (parents before children). Throws std::invalid_argument on a bad index.
std::vector<int> joints_with_ancestors(const Skeleton& skeleton, std::span<const int> targets);

/// Poses of `joints` only (from joints_with_ancestors); `pose` is sized to the whole
/// skeleton and its other entries are left as they were. With `in_root_frame` the root's
/// own transform is taken as the identity, so every pose comes out in the root's frame:
/// the same as R_root^T (p - p_root) of the world pose, without an inverse.
void forward_kinematics(const Skeleton& skeleton, std::span<const float> frame, std::span<const int> joints,
                        bool in_root_frame, Pose& pose);

struct JointPositionsOptions {
  /// Express positions in the root's frame, R_root^T (p - p_root): heading, pitch and roll
  /// removed, so that walking and turning do not dominate (KCS uses this).
  bool in_root_frame = false;
  /// Use End Site positions instead of joint positions for joints that have one.
  bool use_end_sites = false;
};

/// Positions of `joints` for every frame: [n_frames, 3 * joints.size()], x y z per joint.
/// Parallel over frames (TBB), deterministic.
Eigen::MatrixXd joint_positions(const Motion& motion, std::span<const int> joints,
                                const JointPositionsOptions& options = {});

}  // namespace mv
