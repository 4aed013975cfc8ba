#include "engine/segment/skeleton_profile.hpp"

#include <stdexcept>

namespace mv {

namespace {

std::vector<std::string> missing_joints(const Skeleton& skeleton, const SkeletonProfile& profile) {
  std::vector<std::string> missing;
  auto check = [&](const std::string& name) {
    if (skeleton.find_joint(name) < 0) missing.push_back(name);
  };
  check(profile.root);
  for (const NamedJointSet& set : profile.substructures) {
    for (const std::string& joint : set.joints) check(joint);
  }
  for (const std::string& joint : profile.dof_joints) check(joint);
  return missing;
}

ResolvedProfile bind(const Skeleton& skeleton, const SkeletonProfile& profile) {
  ResolvedProfile resolved;
  resolved.name = profile.name;
  resolved.centroid_point = profile.centroid_point;
  for (const NamedJointSet& set : profile.substructures) {
    ResolvedProfile::Substructure sub{set.name, {}};
    for (const std::string& joint : set.joints) sub.joints.push_back(skeleton.find_joint(joint));
    resolved.substructures.push_back(std::move(sub));
  }
  std::vector<bool> wanted(skeleton.joint_count(), false);
  for (const std::string& joint : profile.dof_joints) wanted[skeleton.find_joint(joint)] = true;
  wanted[0] = false;  // the root (translation and heading) never enters a segment vector
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (!wanted[j]) continue;
    const Joint& joint = skeleton.joints[j];
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (is_rotation(joint.channels[c])) resolved.dof_columns.push_back(joint.first_channel + static_cast<int>(c));
    }
  }
  return resolved;
}

}  // namespace

ResolvedProfile resolve_profile(const Skeleton& skeleton, const std::vector<SkeletonProfile>& profiles) {
  std::string report;
  for (const SkeletonProfile& profile : profiles) {
    const std::vector<std::string> missing = missing_joints(skeleton, profile);
    if (missing.empty()) return bind(skeleton, profile);
    report += "\n  profile '" + profile.name + "' is missing:";
    for (const std::string& name : missing) report += " " + name;
  }
  std::string root = skeleton.joints.empty() ? "<none>" : skeleton.joints[0].name;
  throw std::invalid_argument("no skeleton profile fits this skeleton (root '" + root + "', " +
                              std::to_string(skeleton.joint_count()) + " joints)" +
                              (profiles.empty() ? std::string(": no profiles given") : report));
}

}  // namespace mv
