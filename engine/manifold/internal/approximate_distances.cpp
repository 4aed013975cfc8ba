#include "engine/manifold/internal/approximate_distances.hpp"

#include <limits>
#include <new>

#include "engine/numeric/huge_pages.hpp"

namespace mv::internal {

ApproximateDistances::ApproximateDistances(const Eigen::Ref<const PointMatrix>& points) {
  const Eigen::Index n = points.rows();
  const Eigen::Index dims = points.cols();
  const Eigen::RowVectorXd mean = mean_point(points);
  rows_ = n;
  dims_ = dims;
  stride_ = (dims + 15) / 16 * 16;
  // kRowPadding rows after the last, not n rounded up to it: a tile starts at a multiple
  // of kTile (256, not a multiple of the kernel's 6 rows), and the kernel rounds the tile's
  // own row count up from there (found by AddressSanitizer, ComponentLinks.* at n = 300).
  const Eigen::Index padded_rows = n + kRowPadding;
  const size_t bytes = sizeof(float) * static_cast<size_t>(padded_rows * stride_);
  centred_.reset(static_cast<float*>(std::aligned_alloc(64, (bytes + 63) / 64 * 64)));
  if (!centred_) throw std::bad_alloc();
  numeric::advise_huge_pages(centred_.get(), bytes);
  // Zero only the padding here; the rows are first touched by the parallel loop below, so
  // the kernel's page clearing runs on every thread.
  std::fill(centred_.get() + n * stride_, centred_.get() + padded_rows * stride_, 0.0f);
  norm_squared_.resize(static_cast<size_t>(n));
  norm_.resize(static_cast<size_t>(n));
  mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 64), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) {
      float* out = centred_.get() + i * stride_;
      double s = 0;
      for (Eigen::Index c = 0; c < dims; ++c) {
        out[c] = static_cast<float>(points(i, c) - mean[c]);
        s += static_cast<double>(out[c]) * static_cast<double>(out[c]);
      }
      std::fill(out + dims, out + stride_, 0.0f);
      norm_squared_[static_cast<size_t>(i)] = s;
      norm_[static_cast<size_t>(i)] = std::sqrt(s);
    }
  });
  const double u = std::ldexp(1.0, -24);
  const double du = static_cast<double>(dims) * u;
  const double gamma = du / (1.0 - du);
  // γ_D/2 for the Gram entry (‖x‖‖y‖ ≤ (‖x‖+‖y‖)²/4, doubled by the factor 2 of −2xᵀy), 3u
  // for rounding the points to float (and the norms to sqrt), 1e-12 for the double sums;
  // 1 % slack on top.
  coefficient_ = 1.01 * (0.5 * gamma + 3.0 * u + 1e-12);
  if (!(du < 0.5)) coefficient_ = std::numeric_limits<double>::infinity();
}

}  // namespace mv::internal
