#include "engine/skeleton/kinematic_chain.hpp"

#include <stdexcept>
#include <string>

#include "engine/skeleton/axis_rotation.hpp"
#include "engine/skeleton/forward_kinematics.hpp"

namespace mv {

KinematicChain::KinematicChain(const Skeleton& skeleton, std::span<const int> joints, std::span<const int> end_sites,
                               bool in_root_frame)
    : channel_count_(skeleton.channel_count()) {
  const auto n = static_cast<std::size_t>(skeleton.joint_count());
  std::vector<int> targets(joints.begin(), joints.end());
  targets.insert(targets.end(), end_sites.begin(), end_sites.end());
  const std::vector<int> posed = joints_with_ancestors(skeleton, targets);  // validates indices
  std::vector<bool> wants_end_site(n, false);
  for (int j : end_sites) wants_end_site[static_cast<std::size_t>(j)] = true;
  // A joint's orientation is needed by its posed children and by its own wanted End Site.
  std::vector<bool> needs_rotation(n, false);
  for (int j : posed) {
    const Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
    if (joint.parent >= 0) needs_rotation[static_cast<std::size_t>(joint.parent)] = true;
    if (wants_end_site[static_cast<std::size_t>(j)] && joint.end_site)
      needs_rotation[static_cast<std::size_t>(j)] = true;
  }
  for (int j : posed) {
    const Joint& joint = skeleton.joints[static_cast<std::size_t>(j)];
    Step step;
    step.joint = j;
    step.parent = joint.parent;
    step.identity = joint.parent < 0 && in_root_frame;
    step.needs_rotation = needs_rotation[static_cast<std::size_t>(j)];
    step.wants_end_site = wants_end_site[static_cast<std::size_t>(j)];
    step.axis_is_identity = joint.axis == Eigen::Matrix3d::Identity();
    step.offset = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const Channel channel{joint.first_channel + static_cast<int>(c), channel_axis(joint.channels[c])};
      (is_rotation(joint.channels[c]) ? step.rotations : step.translations).push_back(channel);
    }
    step.axis = joint.axis;
    step.has_end_site = joint.end_site.has_value();
    if (joint.end_site) step.end_site_offset = *joint.end_site;
    steps_.push_back(std::move(step));
  }
  rotation_.assign(n, Eigen::Matrix3d::Identity());
  position_.assign(n, Eigen::Vector3d::Zero());
  end_site_.assign(n, Eigen::Vector3d::Zero());
}

void KinematicChain::pose(const float* frame) {
  // Mirrors pose_joint() in forward_kinematics.cpp expression by expression.
  for (const Step& step : steps_) {
    const auto j = static_cast<std::size_t>(step.joint);
    if (step.identity) {
      rotation_[j].setIdentity();
      position_[j].setZero();
    } else {
      Eigen::Vector3d translation = step.offset;
      for (const auto& [column, axis] : step.translations) translation[axis] += frame[column];
      Eigen::Matrix3d local;
      if (step.needs_rotation) {
        Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
        for (const auto& [column, axis] : step.rotations) skeleton_detail::post_rotate(r, axis, frame[column]);
        if (step.axis_is_identity) {
          local = r;
        } else {
          local = skeleton_detail::conjugate(step.axis, r);
        }
      }
      if (step.parent < 0) {
        if (step.needs_rotation) rotation_[j] = local;
        position_[j] = translation;
      } else {
        const auto p = static_cast<std::size_t>(step.parent);
        if (step.needs_rotation) rotation_[j] = skeleton_detail::multiply(rotation_[p], local);
        position_[j] = skeleton_detail::transform(position_[p], rotation_[p], translation);
      }
    }
    if (step.wants_end_site) {
      end_site_[j] = step.has_end_site ? skeleton_detail::transform(position_[j], rotation_[j], step.end_site_offset)
                                       : position_[j];
    }
  }
}

}  // namespace mv
