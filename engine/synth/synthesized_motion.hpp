#pragma once
// Synthesised joint angles on the source skeleton. The vocabulary covers only its DOFs
// (upper-body rotations); every other channel, the root's translation and orientation
// included, is held at the session's mean pose, so the figure performs in place.

#include <Eigen/Core>
#include <vector>

#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// Mean of every channel over the motion frames of `streams` (the session's mean pose).
/// `first_frames[i]` skips stream i's reference pose.
Eigen::RowVectorXf mean_pose(const std::vector<const Motion*>& streams, const std::vector<int>& first_frames);

/// A Motion on `skeleton` whose `dof_columns` take `dof_frames` (frames × dofs, degrees)
/// and whose other channels hold `base_pose`.
Motion synthesized_motion(const Skeleton& skeleton, const std::vector<int>& dof_columns,
                          const Eigen::RowVectorXf& base_pose, const Eigen::MatrixXd& dof_frames, double fps);

}  // namespace mv
