#include "io/archive/internal/skeleton_storage.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "engine/segment/kcs.hpp"

namespace mv::io::internal {

namespace {

constexpr char kUnits[] = "skeleton units (see metres_per_unit)";
constexpr char kUnitFromFile[] = "the file (ASF :units length)";
constexpr char kUnitEstimated[] = "estimated: the rest pose's height (joints and end sites, Y up) taken as 1.70 m";
constexpr double kAssumedHeight_m = 1.70;

constexpr char kChannelCodes[] = "0=Xposition 1=Yposition 2=Zposition 3=Xrotation 4=Yrotation 5=Zrotation";
constexpr char kRotationConvention[] =
    "local rotation = axis * R(channels) * axis^T; R composes a joint's rotation channels left "
    "to right in channel order (BVH convention); angles in degrees";

ArrayOptions small(const char* axes, const char* units = "") {
  return ArrayOptions{.axes = axes, .units = units, .compress = false};
}

template <class T>
std::span<const T> view(const std::vector<T>& values) {
  return {values.data(), values.size()};
}

// "43x3".
std::string format_shape(const std::vector<std::size_t>& shape) {
  std::string text;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text.push_back('x');
    text.append(std::to_string(shape[i]));
  }
  return text;
}

}  // namespace

void write_skeleton(Hdf5File& file, const std::string& group_path, const Skeleton& skeleton) {
  const std::size_t n = skeleton.joints.size();
  std::vector<std::string> names;
  std::vector<std::int32_t> parents, first_channel, channel_count;
  std::vector<double> offsets, axis, end_site;
  std::vector<std::uint8_t> has_end_site;
  std::vector<std::int8_t> channel_types;
  for (const Joint& joint : skeleton.joints) {
    names.push_back(joint.name);
    parents.push_back(joint.parent);
    first_channel.push_back(joint.first_channel);
    channel_count.push_back(static_cast<std::int32_t>(joint.channels.size()));
    for (int i = 0; i < 3; ++i) offsets.push_back(joint.offset[i]);
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 3; ++column) axis.push_back(joint.axis(row, column));
    }
    const Eigen::Vector3d tip = joint.end_site.value_or(Eigen::Vector3d::Zero());
    for (int i = 0; i < 3; ++i) end_site.push_back(tip[i]);
    has_end_site.push_back(joint.end_site.has_value() ? 1 : 0);
    for (ChannelType type : joint.channels) channel_types.push_back(static_cast<std::int8_t>(type));
  }
  file.create_group(group_path);
  file.write_strings(group_path + "/names", names, "joint");
  file.write_array(group_path + "/parents", {n}, view(parents), small("joint"));
  file.write_array(group_path + "/offsets", {n, 3}, view(offsets), small("joint,xyz", kUnits));
  file.write_array(group_path + "/axis", {n, 3, 3}, view(axis), small("joint,row,column"));
  file.write_array(group_path + "/end_site", {n, 3}, view(end_site), small("joint,xyz", kUnits));
  file.write_array(group_path + "/has_end_site", {n}, view(has_end_site), small("joint"));
  file.write_array(group_path + "/channel_types", {channel_types.size()}, view(channel_types), small("channel"));
  file.write_attribute<std::string>(group_path + "/channel_types", "codes", kChannelCodes);
  file.write_array(group_path + "/first_channel", {n}, view(first_channel), small("joint"));
  file.write_array(group_path + "/channel_count", {n}, view(channel_count), small("joint"));
  file.write_attribute<std::string>(group_path, "rotation_convention", kRotationConvention);
  // Every skeleton says how big its unit is: the file's own (ASF), else a guess from the
  // figure's rest height, marked as one so that reading it back does not take it as given.
  if (skeleton.metres_per_unit) {
    file.write_attribute<double>(group_path, "metres_per_unit", *skeleton.metres_per_unit);
    file.write_attribute<std::string>(group_path, "metres_per_unit_source", kUnitFromFile);
  } else if (const double height = body_height(skeleton); height > 0.0) {
    file.write_attribute<double>(group_path, "metres_per_unit", kAssumedHeight_m / height);
    file.write_attribute<std::string>(group_path, "metres_per_unit_source", kUnitEstimated);
  }
}

Skeleton read_skeleton(const Hdf5File& file, const std::string& group_path) {
  const std::vector<std::string> names = file.read_strings(group_path + "/names");
  const std::size_t n = names.size();
  auto read = [&]<class T>(const char* name, std::vector<std::size_t> shape, T /*tag*/) {
    ArrayData<T> data = file.read_array<T>(group_path + "/" + name);
    if (data.shape != shape) {
      throw ArchiveError(
          file.name(), group_path + "/" + name,
          "shape " + format_shape(data.shape) + ", expected " + format_shape(shape) + " (one row per joint name)");
    }
    return std::move(data.values);
  };
  const auto parents = read("parents", {n}, std::int32_t{});
  const auto offsets = read("offsets", {n, 3}, double{});
  const auto axis = read("axis", {n, 3, 3}, double{});
  const auto end_site = read("end_site", {n, 3}, double{});
  const auto has_end_site = read("has_end_site", {n}, std::uint8_t{});
  const auto first_channel = read("first_channel", {n}, std::int32_t{});
  const auto channel_count = read("channel_count", {n}, std::int32_t{});
  const ArrayData<std::int8_t> types = file.read_array<std::int8_t>(group_path + "/channel_types");

  Skeleton skeleton;
  for (std::size_t j = 0; j < n; ++j) {
    Joint joint;
    joint.name = names[j];
    joint.parent = parents[j];
    joint.first_channel = first_channel[j];
    joint.offset = Eigen::Vector3d(offsets[3 * j], offsets[3 * j + 1], offsets[3 * j + 2]);
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 3; ++column) joint.axis(row, column) = axis[9 * j + 3 * row + column];
    }
    if (has_end_site[j] != 0) {
      joint.end_site = Eigen::Vector3d(end_site[3 * j], end_site[3 * j + 1], end_site[3 * j + 2]);
    }
    const std::int64_t begin = first_channel[j], end = begin + channel_count[j];
    if (channel_count[j] < 0 || begin < 0 || end > static_cast<std::int64_t>(types.values.size())) {
      throw ArchiveError(file.name(), group_path + "/first_channel",
                         "joint '" + joint.name + "' has channels [" + std::to_string(begin) + ", " +
                             std::to_string(end) + "), outside the " + std::to_string(types.values.size()) +
                             " channel types");
    }
    for (std::int64_t c = begin; c < end; ++c) {
      const int code = types.values[static_cast<std::size_t>(c)];
      if (code < 0 || code > 5) {
        throw ArchiveError(file.name(), group_path + "/channel_types",
                           "channel " + std::to_string(c) + " has code " + std::to_string(code) + ", expected 0..5");
      }
      joint.channels.push_back(static_cast<ChannelType>(code));
    }
    skeleton.joints.push_back(std::move(joint));
  }
  const bool estimated = file.has_attribute(group_path, "metres_per_unit_source") &&
                         file.read_attribute<std::string>(group_path, "metres_per_unit_source") == kUnitEstimated;
  if (file.has_attribute(group_path, "metres_per_unit") && !estimated) {
    skeleton.metres_per_unit = file.read_attribute<double>(group_path, "metres_per_unit");
  }
  try {
    skeleton.validate();
  } catch (const std::invalid_argument& e) {
    throw ArchiveError(file.name(), group_path, std::string("inconsistent skeleton: ") + e.what());
  }
  if (skeleton.channel_count() != static_cast<int>(types.values.size())) {
    throw ArchiveError(file.name(), group_path + "/channel_types",
                       std::to_string(types.values.size()) + " channel types, but the joints hold " +
                           std::to_string(skeleton.channel_count()) + " channels");
  }
  return skeleton;
}

}  // namespace mv::io::internal
