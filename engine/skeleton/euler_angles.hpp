#pragma once
// Rotation matrix -> Euler angles in any of the six Tait-Bryan orders, in the BVH
// convention of forward_kinematics.hpp: channels compose left to right, so the order
// (a, b, c) means R = R_a(angle0) * R_b(angle1) * R_c(angle2). Angles in degrees.
// Used to re-express rotations in a joint's channel order (ASF axes, synthesis output).

#include <Eigen/Core>
#include <array>

namespace mv {

/// `degrees` plus whole turns, in (-180, 180].
double wrapped_degrees(double degrees);

/// Axes as 0, 1, 2 for X, Y, Z; `axes` must be a permutation of {0, 1, 2}.
using RotationOrder = std::array<int, 3>;

/// Angles with R_axes[0](a0) * R_axes[1](a1) * R_axes[2](a2) = `rotation` (orthonormal,
/// det +1): a1 in [-90, 90], a0 and a2 in (-180, 180]. At gimbal lock (|a1| = 90, where
/// only a0 ± a2 is determined) a2 = 0. Throws std::invalid_argument for a bad order.
Eigen::Vector3d euler_angles_from_matrix(const Eigen::Matrix3d& rotation, const RotationOrder& axes);

/// Of the two Euler solutions of `rotation` (a0, a1, a2) and (a0 + 180, 180 - a1, a2 + 180),
/// each angle shifted by whole turns to lie within 180 of `previous`, the one closest to
/// `previous` (squared distance; ties to the first): keeps written channels continuous
/// across frames instead of jumping at ±180.
Eigen::Vector3d euler_angles_near(const Eigen::Matrix3d& rotation, const RotationOrder& axes,
                                  const Eigen::Vector3d& previous);

}  // namespace mv
