#include "engine/manifold/internal/projection_bounds.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "engine/manifold/internal/gram_kernel.hpp"
#include "engine/manifold/internal/pair_kernels.hpp"

namespace mv::internal {

namespace {

constexpr double kUnitRoundoff = 0x1p-24;

double gamma(double terms) {
  const double nu = terms * kUnitRoundoff;
  return nu / (1.0 - nu);
}

/// Orthonormal directions (rows, double) spanned by centred rows at evenly spaced indices.
std::vector<Eigen::VectorXd> sample_directions(const ApproximateDistances& points,
                                               Eigen::Index wanted) {
  const Eigen::Index n = points.size();
  const Eigen::Index dims = points.dims();
  const Eigen::Index tries = std::min(n, 2 * wanted);
  std::vector<Eigen::VectorXd> basis;
  for (Eigen::Index t = 0; t < tries && static_cast<Eigen::Index>(basis.size()) < wanted; ++t) {
    const Eigen::Index row = (2 * t + 1) * n / (2 * tries);
    const float* x = points.centred_row(row);
    Eigen::VectorXd v(dims);
    for (Eigen::Index c = 0; c < dims; ++c) v[c] = static_cast<double>(x[c]);
    const double original = v.norm();
    if (!(original > 0)) continue;
    for (int pass = 0; pass < 2; ++pass) {
      for (const Eigen::VectorXd& q : basis) v -= q.dot(v) * q;
    }
    const double rest = v.norm();
    // Nearly in the span already: its direction would be mostly rounding.
    if (rest > 1e-3 * original) basis.push_back(v / rest);
  }
  return basis;
}

}  // namespace

ProjectionBounds::ProjectionBounds(const ApproximateDistances& points) {
  points_ = points.size();
  width_ = (points_ + 15) / 16 * 16;
  const Eigen::Index dims = points.dims();
  const Eigen::Index stride = points.stride();
  const std::vector<Eigen::VectorXd> basis = sample_directions(points, kDirections);
  directions_ = static_cast<Eigen::Index>(basis.size());
  if (directions_ == 0) return;

  // Float directions, padded with zero rows for the Gram kernel's whole blocks.
  std::vector<float> rows(static_cast<size_t>((directions_ + kRowPadding) * stride), 0.0f);
  for (Eigen::Index c = 0; c < directions_; ++c) {
    for (Eigen::Index k = 0; k < dims; ++k) {
      rows[static_cast<size_t>(c * stride + k)] = static_cast<float>(basis[static_cast<size_t>(c)][k]);
    }
  }
  // δ and ‖Q‖_F of the float directions, in double.
  double defect = 0, frobenius = 0;
  for (Eigen::Index c = 0; c < directions_; ++c) {
    for (Eigen::Index d = 0; d < directions_; ++d) {
      double g = 0;
      for (Eigen::Index k = 0; k < dims; ++k) {
        g += static_cast<double>(rows[static_cast<size_t>(c * stride + k)]) *
             static_cast<double>(rows[static_cast<size_t>(d * stride + k)]);
      }
      if (c == d) frobenius += g;
      defect += (g - (c == d ? 1.0 : 0.0)) * (g - (c == d ? 1.0 : 0.0));
    }
  }
  orthonormality_ = std::sqrt(1.0 + std::sqrt(defect) + 1e-12);
  spread_gamma_ = 1.01 * gamma(static_cast<double>(directions_ + 2));
  const double projection_gamma = 1.01 * gamma(static_cast<double>(dims)) * std::sqrt(frobenius);

  norm_.resize(static_cast<size_t>(points_));
  error_.resize(static_cast<size_t>(points_));
  for (Eigen::Index i = 0; i < points_; ++i) {
    norm_[static_cast<size_t>(i)] = points.norm(i);
    error_[static_cast<size_t>(i)] = projection_gamma * points.norm(i);
  }
  max_norm_ = *std::max_element(norm_.begin(), norm_.end());
  max_error_ = *std::max_element(error_.begin(), error_.end());
  // Squares of the projections must stay far from float overflow.
  usable_ = std::isfinite(projection_gamma) && max_norm_ < 1e15;
  if (!usable_) return;

  // Projections in tiles of rows through the Gram kernel.
  columns_.assign(static_cast<size_t>(directions_ * width_), 0.0f);
  projection_.assign(static_cast<size_t>(points_ * directions_), 0.0f);
  constexpr Eigen::Index kTile = 256;
  const Eigen::Index ldg = (directions_ + 3) / 4 * 4 + 4;
  tbb::parallel_for(
      tbb::blocked_range<Eigen::Index>(0, (points_ + kTile - 1) / kTile, 1),
      [&](const tbb::blocked_range<Eigen::Index>& r) {
        std::vector<float> g(static_cast<size_t>((kTile + kRowPadding) * ldg));
        for (Eigen::Index t = r.begin(); t != r.end(); ++t) {
          const Eigen::Index row0 = t * kTile;
          const Eigen::Index count = std::min(kTile, points_ - row0);
          gram_tile(points.centred_row(row0), count, rows.data(), directions_, dims, stride,
                    g.data(), ldg);
          for (Eigen::Index a = 0; a < count; ++a) {
            for (Eigen::Index c = 0; c < directions_; ++c) {
              const float value = g[static_cast<size_t>(a * ldg + c)];
              columns_[static_cast<size_t>(c * width_ + row0 + a)] = value;
              projection_[static_cast<size_t>((row0 + a) * directions_ + c)] = value;
            }
          }
        }
      });
}

void ProjectionBounds::projected_row(Eigen::Index i, float* out) const {
  squared_spread(projection_.data() + i * directions_, directions_, columns_.data(), width_, out);
}

float ProjectionBounds::admit_threshold(Eigen::Index i, double limit) const {
  const size_t at = static_cast<size_t>(i);
  const double reach =
      (std::sqrt(std::max(limit, 0.0)) + 1.01 * kUnitRoundoff * (norm_[at] + max_norm_)) *
          orthonormality_ +
      error_[at] + max_error_;
  const double threshold = (1.0 + spread_gamma_) * reach * reach * (1.0 + 1e-6);
  if (!(threshold < static_cast<double>(FLT_MAX))) return FLT_MAX;
  const float rounded = static_cast<float>(threshold);
  return static_cast<double>(rounded) >= threshold ? rounded : std::nextafter(rounded, FLT_MAX);
}

}  // namespace mv::internal
