#pragma once
// Acclaim ASF (skeleton) + AMC (motion) reading, the CMU database's native format.
// Converted to the same Skeleton/channel representation as BVH: one joint per bone,
// placed at the bone's start, rotating by C * M * C^T (C = the bone's `axis`), with
// channels ordered so that composing them left to right gives M.

#include <string>
#include <string_view>

#include "engine/skeleton/skeleton.hpp"
#include "io/motion/parse_error.hpp"

namespace mv::io {

/// Parses ASF text into a skeleton. Offsets are in ASF length units (bone length times
/// the bone direction, as written); Skeleton::metres_per_unit = 0.0254 / `:units length`.
Skeleton parse_asf(std::string_view text, const std::string& source_name);
Skeleton read_asf(const std::string& path);

/// Parses AMC text against `skeleton`. AMC carries no frame rate: `fps` is recorded.
Motion parse_amc(std::string_view text, const Skeleton& skeleton, double fps,
                 const std::string& source_name);
Motion read_amc(const std::string& path, const Skeleton& skeleton, double fps = 120.0);

}  // namespace mv::io
