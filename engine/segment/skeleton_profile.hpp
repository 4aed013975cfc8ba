#pragma once
// Skeleton conventions. A profile names, for one family of skeletons (DAZ-style BVH,
// MotionBuilder-style BVH, ASF/AMC), the kinematic substructures KCS tracks and the
// joints whose rotation channels form a segment vector. Profiles are data (YAML under
// configs/profiles/, loaded by io/); this file only matches them against a skeleton.

#include <string>
#include <vector>

#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// Which point of a joint a KCS centroid averages.
enum class CentroidPoint {
  /// The joint's own position (BVH: where the joint rotates).
  kJoint,
  /// The end of the bone the joint drives: its first child's position, or its End Site.
  /// ASF joints sit at the start of their bone, so method-notes averages bone ends.
  kBoneEnd,
};

struct NamedJointSet {
  std::string name;
  std::vector<std::string> joints;
};

struct SkeletonProfile {
  std::string name;
  /// Name of the root joint this convention uses (part of the recognition).
  std::string root;
  /// Kinematic substructures for KCS (paper: left arm, right arm, torso).
  std::vector<NamedJointSet> substructures;
  /// Joints whose rotation channels form a segment vector (root is never part of it).
  std::vector<std::string> dof_joints;
  CentroidPoint centroid_point = CentroidPoint::kJoint;
};

/// A profile bound to one skeleton: names resolved to indices.
struct ResolvedProfile {
  std::string name;
  struct Substructure {
    std::string name;
    std::vector<int> joints;
  };
  std::vector<Substructure> substructures;
  /// Frame columns of the candidate segment DOFs (rotation channels of dof_joints), in
  /// skeleton column order. Channels that never move are removed later (see segmentation).
  std::vector<int> dof_columns;
  CentroidPoint centroid_point = CentroidPoint::kJoint;
};

/// The first profile whose root and every named joint exist in `skeleton`. Throws
/// std::invalid_argument naming, for each profile, the joints that are missing.
ResolvedProfile resolve_profile(const Skeleton& skeleton, const std::vector<SkeletonProfile>& profiles);

}  // namespace mv
