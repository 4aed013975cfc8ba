// BVH writer: the standard layout (tab indentation, one frame per line), numbers by
// std::to_chars so that read -> write -> read returns identical float values.

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "engine/skeleton/euler_angles.hpp"
#include "engine/skeleton/forward_kinematics.hpp"
#include "io/motion/atomic_file.hpp"
#include "io/motion/bvh.hpp"

namespace mv::io {

std::string BvhWriteOptions::Validate() const {
  if (precision < 0 || precision > 17) {
    return "precision = " + std::to_string(precision) + "; violated: 0 <= precision <= 17";
  }
  return {};
}

namespace {

using mv::RotationOrder;

/// How one joint is written: its channels, and where each written value comes from.
struct JointLayout {
  int joint = 0;
  int depth = 0;
  std::vector<ChannelType> channels;
  /// Per written channel: the input column (>= 0), -1 - k for angle k of `order`, or
  /// kZero for a rotation axis the joint does not turn about.
  std::vector<int> source;
  /// True when the rotation is re-expressed from C * R * C^T (non-identity axis).
  bool re_expressed = false;
  RotationOrder order{};
};

bool is_identity(const Eigen::Matrix3d& axis) {
  return (axis - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-12;
}

ChannelType rotation_channel(int axis) { return static_cast<ChannelType>(3 + axis); }

constexpr int kZero = -100;

JointLayout layout_of(const Joint& joint, int index, int depth, bool three_rotation_channels) {
  JointLayout layout;
  layout.joint = index;
  layout.depth = depth;
  std::vector<int> rotation_axes;
  for (ChannelType type : joint.channels) {
    if (is_rotation(type)) rotation_axes.push_back(channel_axis(type));
  }
  if (rotation_axes.empty() || is_identity(joint.axis)) {
    layout.channels = joint.channels;
    for (std::size_t c = 0; c < joint.channels.size(); ++c)
      layout.source.push_back(joint.first_channel + static_cast<int>(c));
    if (!three_rotation_channels || rotation_axes.empty() || rotation_axes.size() >= 3) return layout;
    // R_a R_b = R_a R_b R_c(0): the missing axes follow the joint's last rotation, at zero.
    std::size_t after_last = 0;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (is_rotation(joint.channels[c])) after_last = c + 1;
    }
    for (int axis = 2; axis >= 0; --axis) {
      if (std::find(rotation_axes.begin(), rotation_axes.end(), axis) != rotation_axes.end()) continue;
      layout.channels.insert(layout.channels.begin() + static_cast<std::ptrdiff_t>(after_last), rotation_channel(axis));
      layout.source.insert(layout.source.begin() + static_cast<std::ptrdiff_t>(after_last), kZero);
    }
    return layout;
  }
  // C * R * C^T is a general rotation even when R turns about one or two axes only, so it
  // is written with all three: the joint's own axes in its order, the missing ones after.
  for (std::size_t a = 0; a < rotation_axes.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (rotation_axes[a] == rotation_axes[b]) {
        throw std::invalid_argument("format_bvh: joint '" + joint.name +
                                    "' lists a rotation axis twice; expected distinct rotation channels");
      }
    }
  }
  std::vector<int> missing;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::find(rotation_axes.begin(), rotation_axes.end(), axis) == rotation_axes.end()) missing.push_back(axis);
  }
  layout.re_expressed = true;
  int angle = 0;
  std::size_t rotations_seen = 0;
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    const ChannelType type = joint.channels[c];
    if (!is_rotation(type)) {
      layout.channels.push_back(type);
      layout.source.push_back(joint.first_channel + static_cast<int>(c));
      continue;
    }
    layout.channels.push_back(type);
    layout.order[angle] = channel_axis(type);
    layout.source.push_back(-1 - angle++);
    if (++rotations_seen == rotation_axes.size()) {
      for (int axis : missing) {
        layout.channels.push_back(rotation_channel(axis));
        layout.order[angle] = axis;
        layout.source.push_back(-1 - angle++);
      }
    }
  }
  return layout;
}

/// Joints in depth-first order (children by index), so that the file's column order
/// follows the hierarchy even for a skeleton built in another order.
std::vector<JointLayout> layouts_of(const Skeleton& skeleton, bool three_rotation_channels) {
  std::vector<std::vector<int>> children(skeleton.joints.size());
  for (int j = 1; j < skeleton.joint_count(); ++j) children[skeleton.joints[j].parent].push_back(j);
  std::vector<JointLayout> layouts;
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  while (!stack.empty()) {
    const auto [joint, depth] = stack.back();
    stack.pop_back();
    layouts.push_back(layout_of(skeleton.joints[joint], joint, depth, three_rotation_channels));
    for (auto child = children[joint].rbegin(); child != children[joint].rend(); ++child) {
      stack.emplace_back(*child, depth + 1);
    }
  }
  return layouts;
}

void check_name(const std::string& name) {
  const bool bad = name.empty() || name.find_first_of("\r\n") != std::string::npos || name.front() == ' ' ||
                   name.front() == '\t' || name.back() == ' ' || name.back() == '\t' || name.back() == '{' ||
                   name == "{" || name == "}";
  if (bad) {
    throw std::invalid_argument("format_bvh: joint name '" + name +
                                "' cannot be written to BVH; expected a non-empty name without line breaks, "
                                "surrounding blanks or a trailing '{'");
  }
}

class NumberWriter {
 public:
  NumberWriter(std::string& out, int precision) : out_(out), precision_(precision) {}

  void channel_value(float value) {
    const std::to_chars_result result = precision_ == 0
                                            ? std::to_chars(buffer_.data(), buffer_.data() + buffer_.size(), value)
                                            : std::to_chars(buffer_.data(), buffer_.data() + buffer_.size(), value,
                                                            std::chars_format::general, precision_);
    out_.append(buffer_.data(), result.ptr);
  }
  /// Offsets and the frame time: shortest form that reads back as the same double.
  void exact(double value) {
    const std::to_chars_result result = std::to_chars(buffer_.data(), buffer_.data() + buffer_.size(), value);
    out_.append(buffer_.data(), result.ptr);
  }

 private:
  std::string& out_;
  int precision_;
  std::array<char, 64> buffer_{};
};

void indent(std::string& out, int depth) { out.append(static_cast<std::size_t>(depth), '\t'); }

void write_offset(std::string& out, NumberWriter& numbers, int depth, const Eigen::Vector3d& offset) {
  indent(out, depth);
  out += "OFFSET";
  for (int i = 0; i < 3; ++i) {
    out += ' ';
    numbers.exact(offset[i]);
  }
  out += '\n';
}

void write_hierarchy(std::string& out, NumberWriter& numbers, const Skeleton& skeleton,
                     const std::vector<JointLayout>& layouts) {
  out += "HIERARCHY\n";
  for (std::size_t l = 0; l < layouts.size(); ++l) {
    const JointLayout& layout = layouts[l];
    const Joint& joint = skeleton.joints[layout.joint];
    indent(out, layout.depth);
    out += layout.depth == 0 ? "ROOT " : "JOINT ";
    out += joint.name;
    out += '\n';
    indent(out, layout.depth);
    out += "{\n";
    write_offset(out, numbers, layout.depth + 1, joint.offset);
    indent(out, layout.depth + 1);
    out += "CHANNELS " + std::to_string(layout.channels.size());
    for (ChannelType type : layout.channels) {
      out += ' ';
      out += to_string(type);
    }
    out += '\n';
    // The next joint in depth-first order is a child, or a sibling of this joint or of an
    // ancestor: close every block down to its depth (End Sites last in their joint).
    const int next_depth = l + 1 < layouts.size() ? layouts[l + 1].depth : 0;
    if (next_depth > layout.depth) continue;
    // Close this joint and its ancestors down to that depth, walking parent links.
    int closing_joint = layout.joint;
    for (int depth = layout.depth; depth >= next_depth;
         --depth, closing_joint = skeleton.joints[closing_joint].parent) {
      const Joint& closing = skeleton.joints[closing_joint];
      if (closing.end_site) {
        indent(out, depth + 1);
        out += "End Site\n";
        indent(out, depth + 1);
        out += "{\n";
        write_offset(out, numbers, depth + 2, *closing.end_site);
        indent(out, depth + 1);
        out += "}\n";
      }
      indent(out, depth);
      out += "}\n";
    }
  }
}

}  // namespace

std::string format_bvh(const Motion& motion, const BvhWriteOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("format_bvh: " + why);
  const Skeleton& skeleton = motion.skeleton;
  skeleton.validate();
  for (const Joint& joint : skeleton.joints) check_name(joint.name);
  const int n_channels = skeleton.channel_count();
  if (motion.frames.cols() != n_channels) {
    throw std::invalid_argument("format_bvh: frames have " + std::to_string(motion.frames.cols()) +
                                " columns, expected " + std::to_string(n_channels) + " (the skeleton's channels)");
  }
  if (motion.frames.rows() < 1) throw std::invalid_argument("format_bvh: frames = 0; violated: frames >= 1");
  if (!(motion.frame_time_s > 0.0) || !std::isfinite(motion.frame_time_s)) {
    throw std::invalid_argument("format_bvh: frame_time_s = " + std::to_string(motion.frame_time_s) +
                                "; violated: 0 < frame_time_s < inf");
  }
  if (!motion.frames.allFinite())
    throw std::invalid_argument("format_bvh: frames contain NaN or Inf; expected finite values");

  const std::vector<JointLayout> layouts = layouts_of(skeleton, options.three_rotation_channels);
  std::string out;
  out.reserve(4096 + static_cast<std::size_t>(motion.frames.size()) * 10);
  NumberWriter numbers(out, options.precision);
  write_hierarchy(out, numbers, skeleton, layouts);
  out += "MOTION\nFrames: " + std::to_string(motion.frame_count()) + "\nFrame Time: ";
  numbers.exact(motion.frame_time_s);
  out += '\n';

  std::vector<Eigen::Vector3d> previous(layouts.size(), Eigen::Vector3d::Zero());
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::span<const float> row(motion.frames.row(f).data(), static_cast<std::size_t>(n_channels));
    bool first_value = true;
    for (std::size_t l = 0; l < layouts.size(); ++l) {
      const JointLayout& layout = layouts[l];
      Eigen::Vector3d angles = Eigen::Vector3d::Zero();
      if (layout.re_expressed) {
        const Eigen::Matrix3d rotation = local_rotation(skeleton.joints[layout.joint], row);
        angles = f == 0 ? euler_angles_from_matrix(rotation, layout.order)
                        : euler_angles_near(rotation, layout.order, previous[l]);
        previous[l] = angles;
      }
      for (std::size_t c = 0; c < layout.source.size(); ++c) {
        const int source = layout.source[c];
        if (!first_value) out += ' ';
        first_value = false;
        double value = source == kZero ? 0.0
                       : source >= 0   ? row[static_cast<std::size_t>(source)]
                                       : angles[-1 - source];
        float written = static_cast<float>(value);
        if (options.wrap_angles && is_rotation(layout.channels[c])) {
          written = static_cast<float>(wrapped_degrees(value));
          if (written <= -180.0f) written = 180.0f;  // float rounding of a value just above -180
        }
        numbers.channel_value(written);
      }
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const Motion& motion, const std::string& path, const BvhWriteOptions& options) {
  write_file_atomically(path, format_bvh(motion, options));
}

}  // namespace mv::io
