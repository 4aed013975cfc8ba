#pragma once
// Squared Euclidean distances for all pairs, in float32 tiles of Gram products
// (‖x‖² + ‖y‖² − 2·xᵀy, gram_kernel.hpp), each with a rigorous error bound, so that callers
// can select candidates cheaply and then decide exactly in double on the few that matter.
//
// Why: an exact double distance costs D multiply-adds per pair; a float GEMM does the same
// work at several times the speed. The bound turns the approximation into an exact method:
// a pair whose lower bound exceeds what is needed can never be the answer.
//
// Error bound. Points are centred in double (translation changes no distance and removes
// the cancellation of large offsets) and rounded to float: x̃ = fl(x − μ). The Gram entry g̃
// of a float GEMM of length D satisfies |g̃ − x̃ᵀỹ| ≤ γ_D·‖x̃‖‖ỹ‖ with γ_D = D·u/(1 − D·u),
// u = 2⁻²⁴, whatever the summation order (Higham, Accuracy and Stability, §3.1). Norms are
// summed in double. Rounding to float moves a distance by at most u·(‖x‖ + ‖y‖). Together,
// |ã − d²| ≤ c·(‖x̃‖ + ‖ỹ‖)² with c = γ_D/2 + 3u (+ double rounding), see bound().

#include "engine/parallel/parallel_for.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include "engine/manifold/internal/gram_kernel.hpp"
#include "engine/manifold/internal/pair_kernels.hpp"
#include "engine/manifold/matrix_types.hpp"

namespace mv::internal {

class ApproximateDistances {
 public:
  using FloatMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// Rows of a tile; 256 keeps a tile (256 KB) in L2 and gives enough tiles to balance.
  static constexpr Eigen::Index kTile = 256;

  explicit ApproximateDistances(const Eigen::Ref<const PointMatrix>& points);

  Eigen::Index size() const { return rows_; }

  /// Approximate squared distance of (i, j) from their Gram entry.
  double approximate(Eigen::Index i, Eigen::Index j, float gram) const {
    return norm_squared_[static_cast<size_t>(i)] + norm_squared_[static_cast<size_t>(j)] -
           2.0 * static_cast<double>(gram);
  }
  /// Bound on |approximate(i, j) − exact squared distance|.
  double bound(Eigen::Index i, Eigen::Index j) const {
    const double s = norm_[static_cast<size_t>(i)] + norm_[static_cast<size_t>(j)];
    return coefficient_ * s * s;
  }

  /// Calls visit(row0, rows, col0, cols, tile) for every tile of the upper block triangle
  /// (col0 >= row0), in parallel; tile(a, b) is the float Gram entry of points (row0 + a,
  /// col0 + b). Diagonal tiles are complete (both (i, j) and (j, i)). `visit` must be
  /// thread-safe; tile values are identical for any thread count.
  template <class Visit>
  void for_each_tile(Visit&& visit) const {
    const Eigen::Index n = size();
    const Eigen::Index blocks = (n + kTile - 1) / kTile;
    std::vector<std::pair<Eigen::Index, Eigen::Index>> tiles;
    tiles.reserve(static_cast<size_t>(blocks * (blocks + 1) / 2));
    for (Eigen::Index a = 0; a < blocks; ++a) {
      for (Eigen::Index b = a; b < blocks; ++b) tiles.emplace_back(a, b);
    }
    mv::parallel_for(tbb::blocked_range<size_t>(0, tiles.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
      // Padded so that the kernel's whole blocks fit: see gram_tile().
      FloatMatrix gram(kTile + 4, kTile + 4);
      for (size_t t = r.begin(); t != r.end(); ++t) {
        const Eigen::Index row0 = tiles[t].first * kTile;
        const Eigen::Index col0 = tiles[t].second * kTile;
        const Eigen::Index rows = std::min(kTile, n - row0);
        const Eigen::Index cols = std::min(kTile, n - col0);
        gram_tile(row(row0), rows, row(col0), cols, dims_, stride_, gram.data(), gram.cols());
        visit(row0, rows, col0, cols, static_cast<const FloatMatrix&>(gram));
      }
    });
  }

 private:
  const float* row(Eigen::Index i) const { return centred_.get() + i * stride_; }

  struct Free {
    void operator()(float* p) const { std::free(p); }
  };
  Eigen::Index rows_ = 0;
  Eigen::Index dims_ = 0;
  Eigen::Index stride_ = 0;                 // floats per row: dims rounded up to 16, zero padded
  std::unique_ptr<float[], Free> centred_;  // kRowPadding zero rows after the last, 64-byte aligned
  std::vector<double> norm_squared_;
  std::vector<double> norm_;
  double coefficient_ = 0;
};

/// Exact Euclidean distance in double (pair_kernels.hpp: squared_distance).
inline double exact_distance(const Eigen::Ref<const PointMatrix>& points, Eigen::Index i, Eigen::Index j) {
  return std::sqrt(squared_distance(points.row(i).data(), points.row(j).data(), points.cols()));
}

/// Mean of the rows, summed in row order (deterministic).
inline Eigen::RowVectorXd mean_point(const Eigen::Ref<const PointMatrix>& points) {
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(points.cols());
  for (Eigen::Index i = 0; i < points.rows(); ++i) mean += points.row(i);
  if (points.rows() > 0) mean /= static_cast<double>(points.rows());
  return mean;
}

}  // namespace mv::internal
