#include "engine/skeleton/forward_kinematics.hpp"

#include <tbb/blocked_range.h>
#include "engine/parallel/parallel_for.hpp"

#include <stdexcept>
#include <string>

#include "engine/skeleton/axis_rotation.hpp"

namespace mv {

namespace {

using skeleton_detail::conjugate;
using skeleton_detail::multiply;
using skeleton_detail::post_rotate;
using skeleton_detail::transform;

void check_frame(const Skeleton& skeleton, std::span<const float> frame) {
  if (static_cast<int>(frame.size()) != skeleton.channel_count()) {
    throw std::invalid_argument("forward_kinematics: frame has " + std::to_string(frame.size()) + " values, expected " +
                                std::to_string(skeleton.channel_count()));
  }
}

void resize(const Skeleton& skeleton, Pose& pose) {
  const auto n = static_cast<std::size_t>(skeleton.joint_count());
  pose.rotation.resize(n);
  pose.position.resize(n);
  pose.end_site.resize(n);
}

// Pose of joint j from its parent's (already posed); a root gets the identity transform
// when `root_identity`.
void pose_joint(const Skeleton& skeleton, std::span<const float> frame, int j, bool root_identity, Pose& pose) {
  const Joint& joint = skeleton.joints[j];
  if (joint.parent < 0 && root_identity) {
    pose.rotation[j].setIdentity();
    pose.position[j].setZero();
  } else {
    Eigen::Vector3d translation = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const ChannelType type = joint.channels[c];
      if (!is_rotation(type)) translation[channel_axis(type)] += frame[joint.first_channel + c];
    }
    const Eigen::Matrix3d local = local_rotation(joint, frame);
    if (joint.parent < 0) {
      pose.rotation[j] = local;
      pose.position[j] = translation;
    } else {
      pose.rotation[j] = multiply(pose.rotation[joint.parent], local);
      pose.position[j] = transform(pose.position[joint.parent], pose.rotation[joint.parent], translation);
    }
  }
  pose.end_site[j] = joint.end_site ? transform(pose.position[j], pose.rotation[j], *joint.end_site) : pose.position[j];
}

}  // namespace

Eigen::Matrix3d channel_rotation(const Joint& joint, std::span<const float> frame) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    const ChannelType type = joint.channels[c];
    if (is_rotation(type)) post_rotate(r, channel_axis(type), frame[joint.first_channel + c]);
  }
  return r;
}

Eigen::Matrix3d local_rotation(const Joint& joint, std::span<const float> frame) {
  // BVH axes are the identity: C * R * C^T would only multiply by exact ones and zeros.
  if (joint.axis == Eigen::Matrix3d::Identity()) return channel_rotation(joint, frame);
  return conjugate(joint.axis, channel_rotation(joint, frame));
}

void forward_kinematics(const Skeleton& skeleton, std::span<const float> frame, Pose& pose) {
  check_frame(skeleton, frame);
  resize(skeleton, pose);
  for (int j = 0; j < skeleton.joint_count(); ++j) pose_joint(skeleton, frame, j, false, pose);
}

std::vector<int> joints_with_ancestors(const Skeleton& skeleton, std::span<const int> targets) {
  std::vector<bool> needed(skeleton.joint_count(), false);
  for (int j : targets) {
    if (j < 0 || j >= skeleton.joint_count()) {
      throw std::invalid_argument("joints_with_ancestors: joint index " + std::to_string(j) + " out of range [0, " +
                                  std::to_string(skeleton.joint_count()) + ")");
    }
    for (int a = j; a >= 0 && !needed[a]; a = skeleton.joints[a].parent) needed[a] = true;
  }
  std::vector<int> joints;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (needed[j]) joints.push_back(j);
  }
  return joints;
}

void forward_kinematics(const Skeleton& skeleton, std::span<const float> frame, std::span<const int> joints,
                        bool in_root_frame, Pose& pose) {
  check_frame(skeleton, frame);
  if (static_cast<int>(pose.rotation.size()) != skeleton.joint_count()) resize(skeleton, pose);
  for (int j : joints) pose_joint(skeleton, frame, j, in_root_frame, pose);
}

Eigen::MatrixXd joint_positions(const Motion& motion, std::span<const int> joints,
                                const JointPositionsOptions& options) {
  const int n_frames = motion.frame_count();
  const int n_channels = motion.skeleton.channel_count();
  for (int j : joints) {
    if (j < 0 || j >= motion.skeleton.joint_count()) {
      throw std::invalid_argument("joint_positions: joint index " + std::to_string(j) + " out of range [0, " +
                                  std::to_string(motion.skeleton.joint_count()) + ")");
    }
  }
  Eigen::MatrixXd out(n_frames, 3 * static_cast<Eigen::Index>(joints.size()));
  mv::parallel_for(tbb::blocked_range<int>(0, n_frames, 256), [&](const tbb::blocked_range<int>& range) {
    Pose pose;
    for (int f = range.begin(); f != range.end(); ++f) {
      forward_kinematics(motion.skeleton, std::span<const float>(motion.frames.row(f).data(), n_channels), pose);
      for (std::size_t i = 0; i < joints.size(); ++i) {
        Eigen::Vector3d p = options.use_end_sites ? pose.end_site[joints[i]] : pose.position[joints[i]];
        if (options.in_root_frame) p = pose.rotation[0].transpose() * (p - pose.position[0]);
        out.block<1, 3>(f, 3 * static_cast<Eigen::Index>(i)) = p.transpose();
      }
    }
  });
  return out;
}

}  // namespace mv
