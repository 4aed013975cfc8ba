#pragma once
// SHA-256 of a source file: the content key that makes ingest idempotent.

#include <string>
#include <string_view>

namespace mv::io {

/// Lower-case hex SHA-256 of `bytes` (64 characters).
std::string sha256_hex(std::string_view bytes);

/// Lower-case hex SHA-256 of the file at `path`, read in 1 MiB blocks. Throws
/// ParseError(path, 0, ...) when the file cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace mv::io
