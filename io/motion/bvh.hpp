#pragma once
// BVH (Biovision hierarchy) reading and writing.
//
// The reader takes what real tools write: any per-joint channel list and order, End Site,
// tabs, CRLF/CR line ends, a UTF-8 BOM, blank lines. Numbers are parsed with
// std::from_chars. Every malformed input throws ParseError with file:line; memory stays
// bounded by the file's real size whatever the header claims.

#include <string>
#include <string_view>

#include "engine/skeleton/skeleton.hpp"
#include "io/motion/parse_error.hpp"

namespace mv::io {

/// Parses BVH text. `source_name` is used in error messages only.
Motion parse_bvh(std::string_view text, const std::string& source_name);

/// Reads and parses a BVH file.
Motion read_bvh(const std::string& path);

struct BvhWriteOptions {
  /// Significant digits for channel values; 9 round-trips float32 exactly.
  int precision = 9;
};

/// BVH text for `motion`. Joints with a non-identity axis (ASF skeletons) are written
/// with their local rotation C*R*C^T re-expressed in the joint's channel order.
std::string format_bvh(const Motion& motion, const BvhWriteOptions& options = {});

/// Writes `motion` to `path` (through a temporary file renamed into place).
void write_bvh(const Motion& motion, const std::string& path, const BvhWriteOptions& options = {});

}  // namespace mv::io
