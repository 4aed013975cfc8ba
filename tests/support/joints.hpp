#pragma once
// Building designed skeletons in tests.

#include <initializer_list>
#include <string>

#include "engine/skeleton/skeleton.hpp"

namespace mv::test {

/// A joint appended to `skeleton` with its channel columns after the previous joints'.
inline int add_joint(Skeleton& skeleton, std::string name, int parent, Eigen::Vector3d offset,
                     std::initializer_list<ChannelType> channels) {
  Joint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.offset = offset;
  joint.channels = channels;
  joint.first_channel = skeleton.channel_count();
  skeleton.joints.push_back(std::move(joint));
  return skeleton.joint_count() - 1;
}

inline constexpr std::initializer_list<ChannelType> kRootChannels = {ChannelType::Xposition, ChannelType::Yposition,
                                                                     ChannelType::Zposition, ChannelType::Zrotation,
                                                                     ChannelType::Yrotation, ChannelType::Xrotation};
inline constexpr std::initializer_list<ChannelType> kZxy = {ChannelType::Zrotation, ChannelType::Xrotation,
                                                            ChannelType::Yrotation};

}  // namespace mv::test
