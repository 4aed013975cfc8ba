#include "engine/manifold/mds.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "engine/manifold/internal/ordered_mean.hpp"
#include "engine/manifold/internal/format.hpp"
#include "engine/manifold/internal/mds_solve.hpp"
#include "engine/manifold/internal/triangle_parts.hpp"

namespace mv {

namespace {

/// For one row i of the upper triangle (columns [begin, n)): returns Σ_j S_ij²·x_j and
/// adds S_ij²·x_i to z[j]. Eight interleaved partial sums: a fixed order, vectorisable
/// without reassociation.
double squared_row_dot_scatter(const float* row, const double* x, double xi, double* z, Eigen::Index begin,
                               Eigen::Index n) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  Eigen::Index j = begin;
  for (; j + 8 <= n; j += 8) {
    for (int l = 0; l < 8; ++l) {
      const double d = row[j + l];
      const double squared = d * d;
      acc[l] += squared * x[j + l];
      z[j + l] += squared * xi;
    }
  }
  double sum = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (; j < n; ++j) {
    const double d = row[j];
    sum += d * d * x[j];
    z[j] += d * d * xi;
  }
  return sum;
}

using internal::ordered_mean;

}  // namespace

DoubleCentredSquaredDistances::DoubleCentredSquaredDistances(const Eigen::Ref<const GeodesicMatrix>& distances)
    : distances_(distances) {
  if (distances.rows() != distances.cols()) {
    throw std::invalid_argument("DoubleCentredSquaredDistances: distance matrix is " +
                                std::to_string(distances.rows()) + "x" + std::to_string(distances.cols()) +
                                ", expected square");
  }
}

void DoubleCentredSquaredDistances::perform_op(const double* x_in, double* y_out) const {
  const Eigen::Index n = rows();
  const double mean_x = ordered_mean(x_in, n);
  Eigen::VectorXd centred(n);
  for (Eigen::Index j = 0; j < n; ++j) centred[j] = x_in[j] - mean_x;
  const double* x = centred.data();
  // S is symmetric, so read only its upper triangle: row i adds Σ_{j>i} S_ij²·x_j to y_i
  // and S_ij²·x_i to y_j. The rows are split into kParts fixed ranges of equal triangle
  // area; each range scatters into its own vector, and the vectors are added in range
  // order afterwards — the same sums in the same order for any thread count.
  const std::vector<Eigen::Index> first = internal::equal_triangle_parts(n, kParts);
  const Eigen::Index parts = static_cast<Eigen::Index>(first.size()) - 1;
  scattered_.assign(static_cast<size_t>(parts * n), 0.0);
  auto part = [&](Eigen::Index p) {
    double* z = scattered_.data() + p * n;
    for (Eigen::Index i = first[static_cast<size_t>(p)]; i < first[static_cast<size_t>(p) + 1]; ++i) {
      y_out[i] = squared_row_dot_scatter(distances_.row(i).data(), x, x[i], z, i + 1, n);
    }
  };
  if (n < 512) {
    for (Eigen::Index p = 0; p < parts; ++p) part(p);
  } else {
    mv::parallel_for(Eigen::Index{0}, parts, part);
  }
  auto gather = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index i = begin; i < end; ++i) {
      double sum = y_out[i];
      for (Eigen::Index p = 0; p < parts && first[static_cast<size_t>(p)] < i; ++p) {
        sum += scattered_[static_cast<size_t>(p * n + i)];
      }
      y_out[i] = sum;
    }
  };
  mv::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 1024),
                   [&](const tbb::blocked_range<Eigen::Index>& r) { gather(r.begin(), r.end()); });
  const double mean_y = ordered_mean(y_out, n);
  for (Eigen::Index i = 0; i < n; ++i) y_out[i] = -0.5 * (y_out[i] - mean_y);
}

std::string_view to_string(EigenSolverStatus status) {
  switch (status) {
    case EigenSolverStatus::not_run:
      return "not_run";
    case EigenSolverStatus::converged:
      return "converged";
    case EigenSolverStatus::not_converged:
      return "not_converged";
    case EigenSolverStatus::numerical_issue:
      return "numerical_issue";
  }
  return "unknown";
}

std::string MdsOptions::Validate() const {
  if (dims < 1) return "dims = " + std::to_string(dims) + "; violated: dims >= 1";
  if (lanczos_vectors != 0 && lanczos_vectors <= dims) {
    return "lanczos_vectors = " + std::to_string(lanczos_vectors) +
           "; violated: lanczos_vectors == 0 or lanczos_vectors > dims";
  }
  if (max_restarts < 1) {
    return "max_restarts = " + std::to_string(max_restarts) + "; violated: max_restarts >= 1";
  }
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    return "tolerance = " + internal::format_number(tolerance) + "; violated: 0 < tolerance < 1";
  }
  return "";
}

namespace internal {

void fix_column_signs(Eigen::MatrixXd& columns) {
  for (Eigen::Index c = 0; c < columns.cols(); ++c) {
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < columns.rows(); ++i) {
      if (std::abs(columns(i, c)) > std::abs(columns(best, c))) best = i;
    }
    if (columns.rows() > 0 && columns(best, c) < 0) columns.col(c) = -columns.col(c);
  }
}

Eigen::VectorXd lanczos_start_vector(Eigen::Index n) {
  // SplitMix64 of the index: a fixed pseudo-random vector, the same on every platform.
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint64_t z = static_cast<std::uint64_t>(i) + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    v[i] = static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
  }
  v.array() -= v.mean();  // B's range is orthogonal to the ones vector
  return v;
}

}  // namespace internal

MdsResult classical_mds(const Eigen::Ref<const GeodesicMatrix>& distances, const MdsOptions& options) {
  DoubleCentredSquaredDistances op(distances);
  return internal::solve_mds(op, options);
}

}  // namespace mv
