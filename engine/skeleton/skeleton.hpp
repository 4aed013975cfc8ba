#pragma once
// The constant description of an articulated figure (Pinocchio's "model"): joints,
// their parents, rest offsets and channel layout. Built by io/ from BVH or ASF/AMC;
// forward kinematics (forward_kinematics.hpp) reads it and never changes it.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mv {

/// One degree of freedom of a joint as it appears in a frame row.
enum class ChannelType { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

/// BVH spelling ("Xrotation" ...); round-trips with channel_type_from_string.
std::string_view to_string(ChannelType type);
/// Parses the BVH spelling; std::nullopt when `name` is not one of the six.
std::optional<ChannelType> channel_type_from_string(std::string_view name);
/// True for the three rotation channels.
bool is_rotation(ChannelType type);
/// 0, 1, 2 for X, Y, Z.
int channel_axis(ChannelType type);

struct Joint {
  std::string name;
  /// Index of the parent joint, -1 for the root. Parents precede children.
  int parent = -1;
  /// Rest position relative to the parent joint, in the parent's frame (skeleton units).
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  /// Channels in file order. Rotations compose left to right as listed
  /// (BVH convention): "Zrotation Xrotation Yrotation" means R = Rz * Rx * Ry.
  std::vector<ChannelType> channels;
  /// Column of this joint's first channel in a frame row.
  int first_channel = 0;
  /// Fixed pre-rotation C of the joint's motion frame: local rotation = C * R(channels) * C^T.
  /// Identity for BVH; ASF's `axis` for ASF/AMC skeletons.
  Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();
  /// End Site offset for leaf joints (BVH "End Site", ASF bone tip of a leaf bone).
  std::optional<Eigen::Vector3d> end_site;
};

/// Immutable skeleton. Joints are in depth-first file order, so a parent's index is
/// always smaller than its children's and one forward pass computes world poses.
struct Skeleton {
  std::vector<Joint> joints;
  /// Metres per skeleton length unit, when the source says (ASF: 0.0254/0.45);
  /// std::nullopt when the file carries no unit (BVH).
  std::optional<double> metres_per_unit;

  int joint_count() const { return static_cast<int>(joints.size()); }
  /// Total number of channels = columns of a frame row.
  int channel_count() const;
  /// Index of the joint called `name`, or -1.
  int find_joint(std::string_view name) const;
  /// "Joint.Xrotation" for every column, in column order.
  std::vector<std::string> channel_names() const;
  /// Throws std::invalid_argument when parents, channel columns or names are inconsistent.
  void validate() const;
};

/// Frames of one stream: row = frame, column = channel (skeleton column order).
/// Angles in degrees, positions in skeleton units. float32, as stored in the archive.
using FrameMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One continuous capture: a skeleton and its frames.
struct Motion {
  Skeleton skeleton;
  FrameMatrix frames;
  /// Seconds between frames (> 0).
  double frame_time_s = 1.0 / 120.0;

  int frame_count() const { return static_cast<int>(frames.rows()); }
  double fps() const { return 1.0 / frame_time_s; }
};

}  // namespace mv
