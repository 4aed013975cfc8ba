#pragma once
// Reading a capture file of any supported format by its extension.

#include <cstdint>
#include <optional>
#include <string>

#include "engine/skeleton/skeleton.hpp"

namespace mv::io {

/// Reads `path` (.bvh, or .amc with the given ASF skeleton file; when `asf_path` is empty
/// the single .asf in the AMC's directory is used). Throws ParseError.
Motion read_motion_file(const std::string& path, const std::string& asf_path = {}, double amc_fps = 120.0);

/// The number of frames of a capture file without parsing it (BVH: its `Frames:` line;
/// AMC: the lines that hold only a frame number), for balancing work before ingest.
/// 0 when the file cannot be read or the count is not found.
std::int64_t probe_frame_count(const std::string& path);

/// Reads a whole file into memory; throws ParseError(path, 0, ...) when it cannot.
std::string read_file_bytes(const std::string& path);

}  // namespace mv::io
