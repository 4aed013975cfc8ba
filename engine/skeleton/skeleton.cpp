#include "engine/skeleton/skeleton.hpp"

#include <array>
#include <stdexcept>
#include <unordered_set>

namespace mv {

namespace {
constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};
}

std::string_view to_string(ChannelType type) { return kChannelNames[static_cast<int>(type)]; }

std::optional<ChannelType> channel_type_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i) {
    if (kChannelNames[i] == name) return static_cast<ChannelType>(i);
  }
  return std::nullopt;
}

bool is_rotation(ChannelType type) {
  return type == ChannelType::Xrotation || type == ChannelType::Yrotation || type == ChannelType::Zrotation;
}

int channel_axis(ChannelType type) { return static_cast<int>(type) % 3; }

int Skeleton::channel_count() const {
  int count = 0;
  for (const Joint& joint : joints) count += static_cast<int>(joint.channels.size());
  return count;
}

int Skeleton::find_joint(std::string_view name) const {
  for (int i = 0; i < joint_count(); ++i) {
    if (joints[i].name == name) return i;
  }
  return -1;
}

std::vector<std::string> Skeleton::channel_names() const {
  std::vector<std::string> names;
  names.reserve(channel_count());
  for (const Joint& joint : joints) {
    for (ChannelType type : joint.channels) {
      names.push_back(joint.name + "." + std::string(to_string(type)));
    }
  }
  return names;
}

void Skeleton::validate() const {
  if (joints.empty()) throw std::invalid_argument("skeleton has no joints");
  std::unordered_set<std::string> seen;
  int column = 0;
  for (int i = 0; i < joint_count(); ++i) {
    const Joint& joint = joints[i];
    if (!seen.insert(joint.name).second) {
      throw std::invalid_argument("duplicate joint name '" + joint.name + "'");
    }
    if ((i == 0) != (joint.parent == -1) || joint.parent >= i) {
      throw std::invalid_argument("joint '" + joint.name + "' has parent " + std::to_string(joint.parent) +
                                  "; expected a preceding joint" + (i == 0 ? " (-1 for the root)" : ""));
    }
    if (joint.first_channel != column) {
      throw std::invalid_argument("joint '" + joint.name + "' starts at column " + std::to_string(joint.first_channel) +
                                  ", expected " + std::to_string(column));
    }
    column += static_cast<int>(joint.channels.size());
  }
}

}  // namespace mv
