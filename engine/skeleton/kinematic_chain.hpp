#pragma once
// Forward kinematics compiled for one fixed set of wanted points, for loops over many
// frames (KCS poses every frame of every stream). forward_kinematics() decodes each joint's
// channel list, checks its axis and poses every End Site on every frame; the chain does that
// decoding once: per joint, the columns of its translation and rotation channels in order,
// whether its fixed axis is the identity, and whether anything wanted needs its orientation
// (a joint whose position is wanted but which has no wanted descendant or End Site needs
// only its parent's orientation, so its own channels are never turned into a rotation).
//
// Same arithmetic, in the same order, as forward_kinematics(skeleton, frame, joints,
// in_root_frame, pose): the wanted positions are bit-identical to its.

#include <Eigen/Core>
#include <span>
#include <utility>
#include <vector>

#include "engine/skeleton/skeleton.hpp"

namespace mv {

class KinematicChain {
 public:
  /// Poses that make position(j) valid for every j in `joints` and end_site(j) for every j
  /// in `end_sites` (a joint's End Site, or the joint itself when it has none). With
  /// `in_root_frame` the root's own transform is the identity (poses in the root's frame).
  /// Throws std::invalid_argument on a bad joint index.
  KinematicChain(const Skeleton& skeleton, std::span<const int> joints, std::span<const int> end_sites,
                 bool in_root_frame);

  /// Channels a frame row must have.
  int channel_count() const { return channel_count_; }

  /// Poses one frame row of channel_count() values. Not thread-safe: one chain per thread.
  void pose(const float* frame);

  const Eigen::Vector3d& position(int joint) const { return position_[static_cast<std::size_t>(joint)]; }
  const Eigen::Vector3d& end_site(int joint) const { return end_site_[static_cast<std::size_t>(joint)]; }

 private:
  /// Column of a channel in the frame row and its axis (0, 1, 2 for X, Y, Z).
  using Channel = std::pair<int, int>;
  struct Step {
    int joint = 0;
    int parent = -1;
    /// The root in the root frame: identity rotation, zero position.
    bool identity = false;
    /// Some wanted point depends on this joint's orientation.
    bool needs_rotation = false;
    bool wants_end_site = false;
    bool axis_is_identity = true;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<Channel> translations;
    std::vector<Channel> rotations;
    Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();
    bool has_end_site = false;
    Eigen::Vector3d end_site_offset = Eigen::Vector3d::Zero();
  };

  int channel_count_ = 0;
  std::vector<Step> steps_;
  std::vector<Eigen::Matrix3d> rotation_;
  std::vector<Eigen::Vector3d> position_;
  std::vector<Eigen::Vector3d> end_site_;
};

}  // namespace mv
