#pragma once
// Skeleton profiles (configs/profiles/*.yaml): the built-in ones are compiled into the
// binary from configs/profiles/, and users may add their own files.

#include <string>
#include <vector>

#include "engine/segment/skeleton_profile.hpp"

namespace mv::io {

/// Parses one profile file's text.
SkeletonProfile parse_profile(const std::string& yaml_text, const std::string& source);

/// The profiles shipped in configs/profiles/ (daz, motionbuilder, asf).
std::vector<SkeletonProfile> builtin_profiles();

/// User profiles from files, followed by the built-in ones (user profiles win).
std::vector<SkeletonProfile> load_profiles(const std::vector<std::string>& files);

}  // namespace mv::io
