#pragma once
// Whether every value of a large buffer is finite, in one streaming pass the compiler
// vectorises (Eigen's allFinite() runs a scalar loop with an early exit).

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace mv::numeric {

/// Index of the first non-finite value of data[0 .. size), or size when all are finite.
inline std::size_t first_non_finite(const double* data, std::size_t size) {
  constexpr std::uint64_t kExponent = 0x7FF0000000000000ull;
  constexpr std::size_t kBlock = 4096;
  for (std::size_t begin = 0; begin < size; begin += kBlock) {
    const std::size_t end = begin + kBlock < size ? begin + kBlock : size;
    std::uint64_t bad = 0;
    for (std::size_t i = begin; i < end; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, data + i, sizeof bits);
      bad |= static_cast<std::uint64_t>((bits & kExponent) == kExponent);
    }
    if (bad) {
      for (std::size_t i = begin; i < end; ++i) {
        std::uint64_t bits;
        std::memcpy(&bits, data + i, sizeof bits);
        if ((bits & kExponent) == kExponent) return i;
      }
    }
  }
  return size;
}

}  // namespace mv::numeric
