#pragma once
// Kernels for the projected neighbour search (projection_bounds.hpp): dot products of one
// row with a few others, exact squared distances, float squared distances of one short
// vector to many stored column-wise, and the indices of the values below a threshold. AVX-512, AVX2 or
// SSE2, chosen at run time (vector_unit.hpp); each sums in a fixed order, so results do not
// depend on the thread count.

#include <Eigen/Core>
#include <vector>

namespace mv::internal {

/// out[m] = x · rows[m·n .. m·n + n) in double for m < count (a fixed summation order).
void dot_rows(const double* x, const double* rows, Eigen::Index count, Eigen::Index n, double* out);

/// ‖x − y‖² in double over n values: lane l (of 32) sums the k ≡ l (mod 32) terms in order
/// with fused multiply-adds, then the lanes are added in a fixed tree. AVX-512 and AVX2 give
/// the same bits; the SSE2 variant (no FMA) may differ in the last ones.
double squared_distance(const double* x, const double* y, Eigen::Index n);

/// out[j] = Σ_c (columns[c·width + j] − p[c])² for j < width (a multiple of 16), summed over
/// c = 0 .. directions−1 in order: every term is non-negative, so the float sum is within a
/// relative γ_{directions+1} of the exact one.
void squared_spread(const float* p, Eigen::Index directions, const float* columns, Eigen::Index width, float* out);

/// Appends every j < count with values[j] ≤ threshold to `out`, in increasing j. Fast when
/// few qualify: whole vectors of larger values are skipped with one comparison.
void append_at_most(const float* values, Eigen::Index count, float threshold, std::vector<Eigen::Index>& out);

}  // namespace mv::internal
