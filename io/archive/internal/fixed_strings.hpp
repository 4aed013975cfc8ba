#pragma once
// How the archive stores text: fixed-length HDF5 strings (H5T_C_S1, UTF-8, null-padded,
// size = the longest value, at least 1 byte). Variable-length strings are never read:
// HDF5 1.10 reads them through its global heap, and on a damaged file those reads crash,
// hang or allocate gigabytes (tests/data/fuzz-regressions/archive-*heap*, *vlen*).

#include <cstddef>
#include <string>
#include <vector>

#include "io/archive/internal/hdf5_handle.hpp"

namespace mv::io::internal {

/// Most bytes one string dataset or attribute may hold (count × size), read or written:
/// a damaged header must not make a reader allocate more.
inline constexpr std::size_t kMaxStringBytes = std::size_t{64} << 20;

/// The stored type for strings of up to `width` bytes (invalid Handle on failure).
Handle fixed_string_type(std::size_t width);

/// Bytes per element that holds every value: the longest, at least 1.
std::size_t string_width(const std::vector<std::string>& values);

/// `values` null-padded to `width` bytes each, back to back.
std::vector<char> pack_strings(const std::vector<std::string>& values, std::size_t width);

/// The inverse: each element up to its first NUL.
std::vector<std::string> unpack_strings(const std::vector<char>& bytes, std::size_t width);

/// "" when `count` elements of the stored type `type` may be read as fixed-length strings;
/// otherwise why not (variable-length, not a string, zero or too many bytes).
std::string unreadable_string_type(hid_t type, std::size_t count);

}  // namespace mv::io::internal
