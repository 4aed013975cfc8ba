#include "engine/manifold/internal/projection_bounds.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <utility>

#include "engine/manifold/internal/approximate_distances.hpp"
#include "engine/manifold/internal/pair_kernels.hpp"

namespace mv::internal {

namespace {

constexpr double kFloatRoundoff = 0x1p-24;
constexpr double kDoubleRoundoff = 0x1p-53;

double gamma(double terms, double roundoff) {
  const double nu = terms * roundoff;
  return nu / (1.0 - nu);
}

/// Orthonormal directions (rows of a directions × dims matrix) spanned by centred rows at
/// evenly spaced indices.
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> sample_directions(
    const Eigen::Ref<const PointMatrix>& points, const Eigen::RowVectorXd& mean, Eigen::Index wanted) {
  const Eigen::Index n = points.rows();
  const Eigen::Index tries = std::min(n, 2 * wanted);
  std::vector<Eigen::RowVectorXd> basis;
  for (Eigen::Index t = 0; t < tries && static_cast<Eigen::Index>(basis.size()) < wanted; ++t) {
    Eigen::RowVectorXd v = points.row((2 * t + 1) * n / (2 * tries)) - mean;
    const double original = v.norm();
    if (!(original > 0)) continue;
    for (int pass = 0; pass < 2; ++pass) {
      for (const Eigen::RowVectorXd& q : basis) v -= q.dot(v) * q;
    }
    const double rest = v.norm();
    // Nearly in the span already: its direction would be mostly rounding.
    if (rest > 1e-3 * original) basis.push_back(v / rest);
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> q(static_cast<Eigen::Index>(basis.size()),
                                                                           points.cols());
  for (size_t c = 0; c < basis.size(); ++c) q.row(static_cast<Eigen::Index>(c)) = basis[c];
  return q;
}

}  // namespace

ProjectionBounds::ProjectionBounds(const Eigen::Ref<const PointMatrix>& points) {
  points_ = points.rows();
  width_ = (points_ + 15) / 16 * 16;
  const Eigen::Index dims = points.cols();
  const Eigen::RowVectorXd mean = mean_point(points);
  const auto q = sample_directions(points, mean, kDirections);
  directions_ = q.rows();
  if (directions_ == 0) return;

  const Eigen::MatrixXd gram = q * q.transpose();
  const double defect = (gram - Eigen::MatrixXd::Identity(directions_, directions_)).norm();
  orthonormality_ = std::sqrt(1.0 + defect + 1e-15);
  spread_gamma_ = 1.01 * gamma(static_cast<double>(directions_ + 2), kFloatRoundoff);
  const double dot_error = 1.01 * gamma(static_cast<double>(dims + 1), kDoubleRoundoff) * std::sqrt(gram.trace());
  const double mean_norm = mean.norm();
  std::vector<double> mean_projection(static_cast<size_t>(directions_));
  dot_rows(mean.data(), q.data(), directions_, dims, mean_projection.data());

  columns_.assign(static_cast<size_t>(directions_ * width_), 0.0f);
  error_.assign(static_cast<size_t>(points_), 0.0);
  std::vector<double> sizes(static_cast<size_t>(points_));  // ‖p̂_i‖
  mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, points_, 64), [&](const tbb::blocked_range<Eigen::Index>& r) {
    std::vector<double> p(static_cast<size_t>(directions_));
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) {
      const double* x = points.row(i).data();
      dot_rows(x, q.data(), directions_, dims, p.data());
      double size = 0;
      for (Eigen::Index c = 0; c < directions_; ++c) {
        const double value = p[static_cast<size_t>(c)] - mean_projection[static_cast<size_t>(c)];
        size += value * value;
        const float rounded = static_cast<float>(value);
        columns_[static_cast<size_t>(c * width_ + i)] = rounded;
      }
      sizes[static_cast<size_t>(i)] = std::sqrt(size);
      error_[static_cast<size_t>(i)] =
          1.01 * (kFloatRoundoff * std::sqrt(size) + dot_error * (points.row(i).norm() + mean_norm));
    }
  });
  max_error_ = *std::max_element(error_.begin(), error_.end());
  // Squared projections must stay far from float overflow.
  const double largest = *std::max_element(sizes.begin(), sizes.end());
  usable_ = std::isfinite(largest) && std::isfinite(max_error_) && largest < 1e15;
}

void ProjectionBounds::projected_row(Eigen::Index i, float* out) const {
  float p[kDirections];
  for (Eigen::Index c = 0; c < directions_; ++c) p[c] = columns_[static_cast<size_t>(c * width_ + i)];
  squared_spread(p, directions_, columns_.data(), width_, out);
}

std::vector<Eigen::Index> ProjectionBounds::locality_order() const {
  const Eigen::Index used = std::min<Eigen::Index>(3, directions_);
  std::vector<float> low(3, 0.0f), high(3, 0.0f);
  for (Eigen::Index c = 0; c < used; ++c) {
    const auto column = columns_.begin() + c * width_;
    const auto [min, max] = std::minmax_element(column, column + points_);
    low[static_cast<size_t>(c)] = *min;
    high[static_cast<size_t>(c)] = *max;
  }
  // Ten bits per coordinate, interleaved.
  std::vector<std::pair<std::uint32_t, Eigen::Index>> keyed(static_cast<size_t>(points_));
  for (Eigen::Index i = 0; i < points_; ++i) {
    std::uint32_t key = 0;
    for (Eigen::Index c = 0; c < used; ++c) {
      const float span = high[static_cast<size_t>(c)] - low[static_cast<size_t>(c)];
      const float at = columns_[static_cast<size_t>(c * width_ + i)] - low[static_cast<size_t>(c)];
      const auto cell = static_cast<std::uint32_t>(span > 0 ? std::min(1023.0f, 1024.0f * at / span) : 0.0f);
      for (int bit = 0; bit < 10; ++bit) key |= ((cell >> bit) & 1u) << (3 * bit + static_cast<int>(c));
    }
    keyed[static_cast<size_t>(i)] = {key, i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Eigen::Index> order;
  order.reserve(keyed.size());
  for (const auto& entry : keyed) order.push_back(entry.second);
  return order;
}

float ProjectionBounds::admit_threshold(Eigen::Index i, double limit) const {
  const double reach = std::sqrt(std::max(limit, 0.0)) * orthonormality_ + error_[static_cast<size_t>(i)] + max_error_;
  const double threshold = (1.0 + spread_gamma_) * reach * reach * (1.0 + 1e-6);
  if (!(threshold < static_cast<double>(FLT_MAX))) return FLT_MAX;
  const float rounded = static_cast<float>(threshold);
  return static_cast<double>(rounded) >= threshold ? rounded : std::nextafter(rounded, FLT_MAX);
}

}  // namespace mv::internal
