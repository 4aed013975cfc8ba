#pragma once
// How many bytes a dataset's stored chunks can hold once decompressed. A damaged
// dataspace can claim any shape; a claim beyond this is refused before anything is
// allocated or read (reading it would fill gigabytes with fill values, or hang).

#include <cstddef>
#include <limits>

namespace mv::io::internal {

// Deflate expands at most about 1032:1; shuffle and fletcher32 add nothing to speak of.
inline constexpr std::size_t kMaxExpansion = 1100;
// Below this a claim is never refused (empty datasets store nothing at all).
inline constexpr std::size_t kUnboundedBytes = std::size_t{1} << 20;

// `claimed`: the bytes the shape and type describe (saturated at SIZE_MAX on overflow).
inline bool storage_can_hold(std::size_t stored, std::size_t claimed) {
  return claimed <= kUnboundedBytes || (claimed - kUnboundedBytes) / kMaxExpansion <= stored;
}

// Product of `dims` times `element` bytes, saturated at SIZE_MAX.
template <typename Dims>
std::size_t saturated_bytes(const Dims& dims, std::size_t element) {
  constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
  std::size_t bytes = element;
  for (const auto d : dims) {
    if (d == 0) return 0;
    bytes = bytes > kMax / d ? kMax : bytes * static_cast<std::size_t>(d);
  }
  return bytes;
}

}  // namespace mv::io::internal
