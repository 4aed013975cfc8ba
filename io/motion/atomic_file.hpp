#pragma once
// Crash-safe file replacement: the bytes go to a temporary file in the target's directory,
// are flushed to disk, and the temporary is renamed over the target. A reader sees the old
// file or the new one, never a partial write; on failure the temporary is removed.

#include <string>
#include <string_view>

namespace mv::io {

/// Writes `bytes` to `path` atomically. Throws std::runtime_error("path: what failed: reason").
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace mv::io
