#pragma once
// Float Gram tiles G = A·Bᵀ for the distance candidates, with the widest vector unit the
// CPU has (AVX-512, AVX2+FMA, or SSE2), chosen at run time. Why not Eigen's product: the
// project builds for baseline x86-64, where Eigen's kernels use SSE2 only, and the
// candidate search is the dominant cost at 2700 dimensions. The choice of kernel changes
// only the rounding of the approximate values, which the error bound covers, never the
// exact neighbours selected from them.

#include <Eigen/Core>

namespace mv::internal {

/// Rows of A and B are `stride` floats apart, `stride` a multiple of 16 with zero padding
/// after the `depth` used values. A has rows_a rows and B rows_b rows, but the kernel reads
/// up to kRowPadding − 1 rows past either (they must exist; zero rows are fine).
/// G(i, j) is written to g[i·ldg + j] for i < rows_a, j < rows_b (ldg ≥ rows_b + 3).
void gram_tile(const float* a, Eigen::Index rows_a, const float* b, Eigen::Index rows_b, Eigen::Index depth,
               Eigen::Index stride, float* g, Eigen::Index ldg);

/// Zero rows the caller must allocate after the last row of A and of B.
inline constexpr Eigen::Index kRowPadding = 12;

/// Name of the kernel this CPU uses ("avx512", "avx2", "sse2"): for benchmark reports.
const char* gram_kernel_name();

}  // namespace mv::internal
