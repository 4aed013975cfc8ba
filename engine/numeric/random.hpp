#pragma once
// Portable seeded randomness. std::uniform_real_distribution and friends are not
// specified bit-for-bit across standard libraries; these are, so a seed gives the same
// vocabulary and the same synthesised motion everywhere.

#include <cmath>
#include <cstdint>
#include <random>

namespace mv {

/// Uniform double in [0, 1) from the top 53 bits of one mt19937_64 draw.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform double in [-1, 1).
inline double uniform_symmetric(std::mt19937_64& rng) { return 2.0 * uniform01(rng) - 1.0; }

/// Uniform integer in [0, n) (n > 0) by rejection, without modulo bias.
inline std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % n;
}

/// Standard normal deviate (Box-Muller on two uniform01 draws; the first is kept off 0).
inline double standard_normal(std::mt19937_64& rng) {
  const double u = 1.0 - uniform01(rng);
  const double v = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
}

/// A seed for stream `index` derived from `seed` (splitmix64), so parallel work items get
/// independent generators whatever the order they run in.
inline std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace mv
