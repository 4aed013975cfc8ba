#include "engine/manifold/streamed_mds.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/manifold/internal/ordered_mean.hpp"
#include "engine/manifold/internal/mds_solve.hpp"

namespace mv {

namespace {

/// Σ_j S_j²·x_j over a whole row, eight interleaved sums in a fixed order.
double squared_row_dot(const float* row, const double* x, Eigen::Index n) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  Eigen::Index j = 0;
  for (; j + 8 <= n; j += 8) {
    for (int l = 0; l < 8; ++l) {
      const double d = row[j + l];
      acc[l] += d * d * x[j + l];
    }
  }
  double sum = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (; j < n; ++j) sum += static_cast<double>(row[j]) * row[j] * x[j];
  return sum;
}

using internal::ordered_mean;

constexpr double kReadBytes = 64.0 * 1024 * 1024;

}  // namespace

Eigen::Index rows_for_bytes(Eigen::Index points, double bytes) {
  // Whole multiples of 256 rows when that many fit: the HDF5 store's default tile side,
  // so a read never takes part of a tile (which would be read again by the next one).
  constexpr Eigen::Index kAlignment = 256;
  const Eigen::Index rows = std::max<Eigen::Index>(
      1, static_cast<Eigen::Index>(bytes / (4.0 * static_cast<double>(std::max<Eigen::Index>(points, 1)))));
  return rows >= kAlignment ? rows / kAlignment * kAlignment : rows;
}

StreamedDoubleCentredSquaredDistances::StreamedDoubleCentredSquaredDistances(const GeodesicStore& store,
                                                                             Eigen::Index rows_per_read)
    : store_(store), rows_per_read_(std::max<Eigen::Index>(1, rows_per_read)) {}

void StreamedDoubleCentredSquaredDistances::perform_op(const double* x_in, double* y_out) const {
  const Eigen::Index n = rows();
  const double mean_x = ordered_mean(x_in, n);
  Eigen::VectorXd x(n);
  for (Eigen::Index j = 0; j < n; ++j) x[j] = x_in[j] - mean_x;
  for (Eigen::Index begin = 0; begin < n; begin += rows_per_read_) {
    const Eigen::Index count = std::min(rows_per_read_, n - begin);
    buffer_.resize(count, n);
    store_.read_block(begin, 0, buffer_);
    mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, count, 8), [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index i = r.begin(); i != r.end(); ++i)
        y_out[begin + i] = squared_row_dot(buffer_.row(i).data(), x.data(), n);
    });
  }
  const double mean_y = ordered_mean(y_out, n);
  for (Eigen::Index i = 0; i < n; ++i) y_out[i] = -0.5 * (y_out[i] - mean_y);
}

MdsResult streamed_classical_mds(const GeodesicStore& store, const MdsOptions& options) {
  StreamedDoubleCentredSquaredDistances op(store, rows_for_bytes(store.points(), kReadBytes));
  return internal::solve_mds(op, options);
}

Eigen::VectorXd streamed_residual_variance(const GeodesicStore& store,
                                           const Eigen::Ref<const Eigen::MatrixXd>& embedding) {
  const Eigen::Index n = store.points();
  const Eigen::Index dims = embedding.cols();
  if (embedding.rows() != n) {
    throw std::invalid_argument("streamed_residual_variance: embedding has " + std::to_string(embedding.rows()) +
                                " rows, expected " + std::to_string(n));
  }
  Eigen::VectorXd result = Eigen::VectorXd::Constant(dims, std::nan(""));
  if (n < 3 || dims == 0) return result;
  // Shifted one-pass moments (as residual_variance.cpp): shifts = mean distances from point 0.
  GeodesicMatrix first(1, n);
  store.read_block(0, 0, first);
  double shift_x = 0;
  for (Eigen::Index j = 1; j < n; ++j) shift_x += first(0, j);
  shift_x /= static_cast<double>(n - 1);
  Eigen::VectorXd shift_y = Eigen::VectorXd::Zero(dims);
  for (Eigen::Index j = 1; j < n; ++j) {
    double squared = 0;
    for (Eigen::Index m = 0; m < dims; ++m) {
      const double d = embedding(j, m) - embedding(0, m);
      squared += d * d;
      shift_y[m] += std::sqrt(squared);
    }
  }
  shift_y /= static_cast<double>(n - 1);
  // Per row: count, sx, sxx, then sy, syy, sxy per dimension; rows summed in order.
  const Eigen::Index width = 3 + 3 * dims;
  Eigen::MatrixXd moments = Eigen::MatrixXd::Zero(width, n);
  const Eigen::Index rows_per_read = rows_for_bytes(n, kReadBytes);
  GeodesicMatrix buffer;
  for (Eigen::Index begin = 0; begin < n; begin += rows_per_read) {
    const Eigen::Index count = std::min(rows_per_read, n - begin);
    buffer.resize(count, n);
    store.read_block(begin, 0, buffer);
    mv::parallel_for(Eigen::Index{0}, count, [&](Eigen::Index r) {
      const Eigen::Index i = begin + r;
      double* mo = moments.col(i).data();
      for (Eigen::Index j = i + 1; j < n; ++j) {
        const double dx = buffer(r, j) - shift_x;
        mo[0] += 1;
        mo[1] += dx;
        mo[2] += dx * dx;
        double squared = 0;
        for (Eigen::Index m = 0; m < dims; ++m) {
          const double d = embedding(j, m) - embedding(i, m);
          squared += d * d;
          const double dy = std::sqrt(squared) - shift_y[m];
          mo[3 + 3 * m] += dy;
          mo[4 + 3 * m] += dy * dy;
          mo[5 + 3 * m] += dx * dy;
        }
      }
    });
  }
  Eigen::VectorXd total = Eigen::VectorXd::Zero(width);
  for (Eigen::Index i = 0; i < n; ++i) total += moments.col(i);
  const double c = total[0];
  const double vx = total[2] - total[1] * total[1] / c;
  for (Eigen::Index m = 0; m < dims; ++m) {
    const double sy = total[3 + 3 * m], syy = total[4 + 3 * m], sxy = total[5 + 3 * m];
    const double vy = syy - sy * sy / c;
    const double cxy = sxy - total[1] * sy / c;
    result[m] = (vx > 0 && vy > 0) ? 1.0 - cxy * cxy / (vx * vy) : 1.0;
  }
  return result;
}

}  // namespace mv
