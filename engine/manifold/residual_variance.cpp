#include "engine/manifold/residual_variance.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mv {

namespace {

/// Shifted moment sums for the correlation of x (input distance) and y_m (embedding
/// distance in the first m + 1 dimensions). The shifts keep the one-pass sums accurate.
struct Moments {
  double count = 0, sx = 0, sxx = 0;
  std::vector<double> sy, syy, sxy;

  explicit Moments(Eigen::Index dims) : sy(dims, 0.0), syy(dims, 0.0), sxy(dims, 0.0) {}
  void add(const Moments& other) {
    count += other.count;
    sx += other.sx;
    sxx += other.sxx;
    for (size_t m = 0; m < sy.size(); ++m) {
      sy[m] += other.sy[m];
      syy[m] += other.syy[m];
      sxy[m] += other.sxy[m];
    }
  }
};

/// Adds the pairs (i, j > i) to `mo`: x = input distances of row i, y = row-major embedding.
/// The sums live in local arrays for the loop (the compiler keeps them in registers; through
/// the vectors it had to store every update), then go to `mo` once.
void accumulate_row(Eigen::Index i, Eigen::Index n, const double* x, const double* y, Eigen::Index dims, double shift_x,
                    const double* shift_y, Moments& mo) {
  constexpr Eigen::Index kMaxDims = 8;
  if (dims > kMaxDims) {  // rare: more dimensions than anyone plots; the plain loop
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dx = x[j] - shift_x;
      mo.count += 1;
      mo.sx += dx;
      mo.sxx += dx * dx;
      double squared = 0;
      for (Eigen::Index m = 0; m < dims; ++m) {
        const double d = y[j * dims + m] - y[i * dims + m];
        squared += d * d;
        const double dy = std::sqrt(squared) - shift_y[m];
        mo.sy[static_cast<size_t>(m)] += dy;
        mo.syy[static_cast<size_t>(m)] += dy * dy;
        mo.sxy[static_cast<size_t>(m)] += dx * dy;
      }
    }
    return;
  }
  double sx = 0, sxx = 0, sy[kMaxDims] = {}, syy[kMaxDims] = {}, sxy[kMaxDims] = {};
  const double* yi = y + i * dims;
  for (Eigen::Index j = i + 1; j < n; ++j) {
    const double dx = x[j] - shift_x;
    sx += dx;
    sxx += dx * dx;
    const double* yj = y + j * dims;
    double squared = 0;
    for (Eigen::Index m = 0; m < dims; ++m) {
      const double d = yj[m] - yi[m];
      squared += d * d;
      const double dy = std::sqrt(squared) - shift_y[m];
      sy[m] += dy;
      syy[m] += dy * dy;
      sxy[m] += dx * dy;
    }
  }
  mo.count += static_cast<double>(n - i - 1);
  mo.sx += sx;
  mo.sxx += sxx;
  for (Eigen::Index m = 0; m < dims; ++m) {
    mo.sy[static_cast<size_t>(m)] += sy[m];
    mo.syy[static_cast<size_t>(m)] += syy[m];
    mo.sxy[static_cast<size_t>(m)] += sxy[m];
  }
}

/// `row_distances(i, out)` fills out[j] (j > i) with the input distance of (i, j).
template <class RowDistances>
Eigen::VectorXd residual_variance_from_rows(Eigen::Index n, const Eigen::Ref<const Eigen::MatrixXd>& embedding,
                                            RowDistances&& row_distances) {
  const Eigen::Index dims = embedding.cols();
  if (embedding.rows() != n) {
    throw std::invalid_argument("residual_variance: embedding has " + std::to_string(embedding.rows()) +
                                " rows, expected " + std::to_string(n));
  }
  Eigen::VectorXd result = Eigen::VectorXd::Constant(dims, std::nan(""));
  if (n < 3 || dims == 0) return result;
  // Shifts: the mean distances from point 0 (any typical value will do).
  std::vector<double> first(static_cast<size_t>(n));
  row_distances(0, first.data());
  double shift_x = 0;
  for (Eigen::Index j = 1; j < n; ++j) shift_x += first[static_cast<size_t>(j)];
  shift_x /= static_cast<double>(n - 1);
  std::vector<double> shift_y(static_cast<size_t>(dims), 0.0);
  for (Eigen::Index j = 1; j < n; ++j) {
    double squared = 0;
    for (Eigen::Index m = 0; m < dims; ++m) {
      const double d = embedding(j, m) - embedding(0, m);
      squared += d * d;
      shift_y[static_cast<size_t>(m)] += std::sqrt(squared);
    }
  }
  for (double& s : shift_y) s /= static_cast<double>(n - 1);

  // Row-major copy: the dims coordinates of a point are adjacent.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows_y = embedding;
  std::vector<Moments> per_row(static_cast<size_t>(n), Moments(dims));
  mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 16), [&](const tbb::blocked_range<Eigen::Index>& r) {
    std::vector<double> x(static_cast<size_t>(n));
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) {
      row_distances(i, x.data());
      accumulate_row(i, n, x.data(), rows_y.data(), dims, shift_x, shift_y.data(), per_row[static_cast<size_t>(i)]);
    }
  });
  Moments total(dims);
  for (const Moments& mo : per_row) total.add(mo);
  const double c = total.count;
  const double vx = total.sxx - total.sx * total.sx / c;
  for (Eigen::Index m = 0; m < dims; ++m) {
    const size_t mm = static_cast<size_t>(m);
    const double vy = total.syy[mm] - total.sy[mm] * total.sy[mm] / c;
    const double cxy = total.sxy[mm] - total.sx * total.sy[mm] / c;
    if (vx > 0 && vy > 0) {
      const double r = cxy / std::sqrt(vx * vy);
      result[m] = 1.0 - r * r;
    } else {
      result[m] = 1.0;  // a constant embedding (or input) explains nothing
    }
  }
  return result;
}

}  // namespace

Eigen::VectorXd residual_variance(const Eigen::Ref<const GeodesicMatrix>& distances,
                                  const Eigen::Ref<const Eigen::MatrixXd>& embedding) {
  if (distances.rows() != distances.cols()) {
    throw std::invalid_argument("residual_variance: distance matrix is " + std::to_string(distances.rows()) + "x" +
                                std::to_string(distances.cols()) + ", expected square");
  }
  const Eigen::Index n = distances.rows();
  return residual_variance_from_rows(n, embedding, [&](Eigen::Index i, double* out) {
    for (Eigen::Index j = i + 1; j < n; ++j) out[j] = distances(i, j);
  });
}

Eigen::VectorXd residual_variance_euclidean(const Eigen::Ref<const PointMatrix>& points,
                                            const Eigen::Ref<const Eigen::MatrixXd>& embedding) {
  const Eigen::Index n = points.rows();
  return residual_variance_from_rows(n, embedding, [&](Eigen::Index i, double* out) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      out[j] = std::sqrt((points.row(i) - points.row(j)).squaredNorm());
    }
  });
}

}  // namespace mv
