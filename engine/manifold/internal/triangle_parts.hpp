#pragma once
// Row ranges over the upper triangle of an N×N symmetric matrix that hold about equal
// numbers of entries (rows near the top are longer), for the products that read only the
// upper triangle (mds.cpp, block_product.cpp). Fixed by N alone, so the per-range partial
// sums, added in range order, are the same for any thread count.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace mv::internal {

/// Boundaries first[0] = 0 < ... < first[parts] = n of min(max_parts, max(1, n / 64)) ranges.
inline std::vector<Eigen::Index> equal_triangle_parts(Eigen::Index n, Eigen::Index max_parts) {
  const Eigen::Index parts = std::min<Eigen::Index>(max_parts, std::max<Eigen::Index>(1, n / 64));
  std::vector<Eigen::Index> first(static_cast<size_t>(parts) + 1);
  for (Eigen::Index p = 0; p <= parts; ++p) {
    const double left = 1.0 - static_cast<double>(p) / static_cast<double>(parts);
    first[static_cast<size_t>(p)] =
        p == parts ? n : n - static_cast<Eigen::Index>(std::llround(static_cast<double>(n) * std::sqrt(left)));
  }
  return first;
}

}  // namespace mv::internal
