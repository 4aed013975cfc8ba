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

/// Parses BVH text. `source_name` is used in error messages only. Joints, names, offsets,
/// channels (any order, position channels on any joint) and End Sites as in the file;
/// axes are identity; frames as float32. Throws ParseError "source:line: what, expected ...".
Motion parse_bvh(std::string_view text, const std::string& source_name);

/// Reads and parses a BVH file.
Motion read_bvh(const std::string& path);

struct BvhWriteOptions {
  /// Significant digits for channel values. 0 (default): the shortest text that reads
  /// back as the same float32 (std::to_chars), so read -> write -> read is exact.
  /// 1..17: that many significant digits (9 also round-trips float32, in longer text;
  /// fewer digits make smaller, lossy files). Offsets and the frame time are always
  /// written in the shortest form that reads back as the same double.
  int precision = 0;
  /// Write every joint that rotates with three rotation channels, the missing axes at zero
  /// after its own (the same rotation): readers such as Blender's take only zero or three
  /// (ASF clavicles have two, knees one). Off: the skeleton's own channels.
  bool three_rotation_channels = true;
  /// Write every rotation value in (-180, 180] (the same rotation; what tools that blend
  /// or retarget Euler curves expect). Off: values as they are. With both options off,
  /// read -> write -> read is exact.
  bool wrap_angles = false;

  /// Empty when valid, else "field = value; violated: condition".
  std::string Validate() const;
};

/// BVH text for `motion`: tab-indented hierarchy with joints in depth-first order
/// (children by index), one frame per line. Joints with a non-identity axis (ASF
/// skeletons) are written with their local rotation C*R*C^T re-expressed as Euler angles
/// in the joint's channel order (a joint rotating about fewer than three axes gains the
/// missing rotation channels after its own, since C*R*C^T is a general rotation); angles
/// are kept continuous across frames. The written file has identity axes and the same
/// forward kinematics. Throws std::invalid_argument for an inconsistent skeleton, a frame
/// matrix of the wrong width, zero frames, non-finite values or frame time, or invalid
/// options.
std::string format_bvh(const Motion& motion, const BvhWriteOptions& options = {});

/// Writes `motion` to `path` through a temporary file in the same directory, flushed and
/// renamed into place (never a partial file). Throws std::runtime_error on I/O failure.
void write_bvh(const Motion& motion, const std::string& path, const BvhWriteOptions& options = {});

}  // namespace mv::io
