#include "engine/skeleton/forward_kinematics.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mv {

namespace {

Eigen::Matrix3d axis_rotation(int axis, double degrees) {
  const double radians = degrees * std::numbers::pi / 180.0;
  const double c = std::cos(radians);
  const double s = std::sin(radians);
  Eigen::Matrix3d r;
  switch (axis) {
    case 0: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return r;
}

}  // namespace

Eigen::Matrix3d channel_rotation(const Joint& joint, std::span<const float> frame) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    const ChannelType type = joint.channels[c];
    if (is_rotation(type)) r = r * axis_rotation(channel_axis(type), frame[joint.first_channel + c]);
  }
  return r;
}

Eigen::Matrix3d local_rotation(const Joint& joint, std::span<const float> frame) {
  return joint.axis * channel_rotation(joint, frame) * joint.axis.transpose();
}

void forward_kinematics(const Skeleton& skeleton, std::span<const float> frame, Pose& pose) {
  const int n = skeleton.joint_count();
  if (static_cast<int>(frame.size()) != skeleton.channel_count()) {
    throw std::invalid_argument("forward_kinematics: frame has " + std::to_string(frame.size()) +
                                " values, expected " + std::to_string(skeleton.channel_count()));
  }
  pose.rotation.resize(n);
  pose.position.resize(n);
  pose.end_site.resize(n);
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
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
      pose.rotation[j] = pose.rotation[joint.parent] * local;
      pose.position[j] = pose.position[joint.parent] + pose.rotation[joint.parent] * translation;
    }
    pose.end_site[j] =
        joint.end_site ? Eigen::Vector3d(pose.position[j] + pose.rotation[j] * *joint.end_site)
                       : pose.position[j];
  }
}

Eigen::MatrixXd joint_positions(const Motion& motion, std::span<const int> joints,
                                const JointPositionsOptions& options) {
  const int n_frames = motion.frame_count();
  const int n_channels = motion.skeleton.channel_count();
  for (int j : joints) {
    if (j < 0 || j >= motion.skeleton.joint_count()) {
      throw std::invalid_argument("joint_positions: joint index " + std::to_string(j) +
                                  " out of range [0, " +
                                  std::to_string(motion.skeleton.joint_count()) + ")");
    }
  }
  Eigen::MatrixXd out(n_frames, 3 * static_cast<Eigen::Index>(joints.size()));
  tbb::parallel_for(tbb::blocked_range<int>(0, n_frames, 256), [&](const tbb::blocked_range<int>& range) {
    Pose pose;
    for (int f = range.begin(); f != range.end(); ++f) {
      forward_kinematics(motion.skeleton,
                         std::span<const float>(motion.frames.row(f).data(), n_channels), pose);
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
