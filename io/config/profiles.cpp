#include "io/config/profiles.hpp"

#include "io/config/builtin_profiles.hpp"
#include "io/config/field_reader.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::io {

SkeletonProfile parse_profile(const std::string& yaml_text, const std::string& source) {
  FieldReader top(parse_yaml(yaml_text, source), "", source);
  SkeletonProfile profile;
  top.read("name", profile.name);
  top.read("root", profile.root);
  std::string point = "joint";
  top.read("centroid_point", point);
  if (point == "joint")
    profile.centroid_point = CentroidPoint::kJoint;
  else if (point == "bone_end")
    profile.centroid_point = CentroidPoint::kBoneEnd;
  else
    top.fail("centroid_point", "expected joint or bone_end, found '" + point + "'");
  for (FieldReader& sub : top.children("substructures")) {
    NamedJointSet set;
    sub.read("name", set.name);
    sub.read("joints", set.joints);
    if (set.name.empty() || set.joints.empty()) sub.fail("joints", "expected a name and a non-empty list of joints");
    sub.finish();
    profile.substructures.push_back(std::move(set));
  }
  top.read("dof_joints", profile.dof_joints);
  top.finish();
  if (profile.name.empty()) top.fail("name", "expected a profile name");
  if (profile.root.empty()) top.fail("root", "expected the root joint's name");
  if (profile.substructures.empty()) top.fail("substructures", "expected at least one substructure");
  if (profile.substructures.size() > 30) top.fail("substructures", "expected at most 30 substructures");
  if (profile.dof_joints.empty()) top.fail("dof_joints", "expected at least one joint");
  return profile;
}

std::vector<SkeletonProfile> builtin_profiles() {
  std::vector<SkeletonProfile> profiles;
  for (const BuiltinProfileText& text : builtin_profile_texts()) {
    profiles.push_back(parse_profile(text.yaml, "configs/profiles/" + text.file));
  }
  return profiles;
}

std::vector<SkeletonProfile> load_profiles(const std::vector<std::string>& files) {
  std::vector<SkeletonProfile> profiles;
  for (const std::string& file : files) profiles.push_back(parse_profile(read_file_bytes(file), file));
  for (SkeletonProfile& builtin : builtin_profiles()) profiles.push_back(std::move(builtin));
  return profiles;
}

}  // namespace mv::io
