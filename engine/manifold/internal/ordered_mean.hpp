#pragma once
// A mean summed in index order: the same bits whatever the thread count or vector unit.

#include <Eigen/Core>

namespace mv::internal {

inline double ordered_mean(const double* x, Eigen::Index n) {
  double sum = 0;
  for (Eigen::Index i = 0; i < n; ++i) sum += x[i];
  return sum / static_cast<double>(n);
}

}  // namespace mv::internal
