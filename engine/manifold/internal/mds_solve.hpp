#pragma once
// The eigensolve of classical MDS for any Spectra operator (mds.cpp's steps: Spectra's
// Lanczos for the largest algebraic eigenvalues, column signs fixed, Y = V·diag(√λ₊)),
// shared by the in-memory and streamed operators.

#include <Spectra/SymEigsSolver.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/manifold/mds.hpp"

namespace mv::internal {

/// Up to this many points a failed Lanczos result is recomputed densely (B materialised
/// column by column through the operator: N matrix-vector products and an O(N³) solve).
inline constexpr Eigen::Index kDenseFallbackPoints = 1500;

/// Largest ‖B·v − λ·v‖ / max|λ| over the pairs (+∞ when a value is not finite). Why check:
/// Spectra 1.0's restarted Lanczos returns wrong pairs with a "converged" status when B has
/// only a few distinct eigenvalues (a rank-deficient B, e.g. points on a line, whose Krylov
/// space is invariant after two steps; yixuan/spectra#159).
template <class Op>
double worst_relative_residual(Op& op, const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors) {
  if (!values.allFinite() || !vectors.allFinite() || values.size() == 0) return std::numeric_limits<double>::infinity();
  const double scale = std::max(values.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  Eigen::VectorXd bv(vectors.rows());
  double worst = 0;
  for (Eigen::Index m = 0; m < values.size(); ++m) {
    op.perform_op(vectors.col(m).data(), bv.data());
    worst = std::max(worst, (bv - values[m] * vectors.col(m)).norm() / scale);
  }
  return worst;
}

/// The top `nev` eigenpairs from the materialised operator (descending).
template <class Op>
void dense_eigenpairs(Op& op, Eigen::Index nev, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
  const Eigen::Index n = op.rows();
  Eigen::MatrixXd b(n, n);
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    unit[j] = 1.0;
    op.perform_op(unit.data(), b.col(j).data());
    unit[j] = 0.0;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(0.5 * (b + b.transpose()));
  values = dense.eigenvalues().tail(nev).reverse();
  vectors = dense.eigenvectors().rightCols(nev).rowwise().reverse();
}

template <class Op>
MdsResult solve_mds(Op& op, const MdsOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("MdsOptions: " + why);
  const Eigen::Index n = op.rows();
  if (n < options.dims + 2) {
    throw std::invalid_argument("classical_mds: " + std::to_string(n) + " points for " + std::to_string(options.dims) +
                                " dimensions; need at least dims + 2");
  }
  const Eigen::Index nev = options.dims;
  const Eigen::Index ncv = options.lanczos_vectors > 0
                               ? std::min<Eigen::Index>(options.lanczos_vectors, n)
                               : std::min<Eigen::Index>(std::max<Eigen::Index>(2 * nev + 1, 20), n);
  Spectra::SymEigsSolver<Op> solver(op, nev, ncv);
  const Eigen::VectorXd v0 = lanczos_start_vector(n);
  solver.init(v0.data());
  MdsResult result;
  result.summary.lanczos_vectors = ncv;
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  std::string failure;  // why the Lanczos pairs cannot be used; empty when they can
  try {
    solver.compute(Spectra::SortRule::LargestAlge, options.max_restarts, options.tolerance,
                   Spectra::SortRule::LargestAlge);
    result.summary.iterations = solver.num_iterations();
    result.summary.matrix_vector_products = solver.num_operations();
    switch (solver.info()) {
      case Spectra::CompInfo::Successful:
        result.summary.status = EigenSolverStatus::converged;
        result.summary.message.clear();
        break;
      case Spectra::CompInfo::NotConverging:
        result.summary.status = EigenSolverStatus::not_converged;
        result.summary.message = "Lanczos did not converge in " + std::to_string(options.max_restarts) +
                                 " restarts; raise max_restarts or lanczos_vectors";
        break;
      default:
        failure = "Lanczos reported a numerical issue";
    }
    if (failure.empty()) {
      values = solver.eigenvalues();
      vectors = solver.eigenvectors();
      if (result.summary.status == EigenSolverStatus::converged) {
        if (const double residual = worst_relative_residual(op, values, vectors); !(residual <= 1e-6)) {
          failure = "Lanczos returned eigenpairs with relative residual " + std::to_string(residual);
        }
      }
    }
  } catch (const std::runtime_error& e) {  // Spectra throws when its tridiagonal solve fails
    failure = std::string("Lanczos failed (") + e.what() + ")";
  }
  if (!failure.empty()) {
    if (n > kDenseFallbackPoints) {
      result.summary.status = EigenSolverStatus::numerical_issue;
      result.summary.message = failure + "; B may have few distinct eigenvalues (points on a low-dimensional flat?)";
      return result;
    }
    dense_eigenpairs(op, nev, values, vectors);
    result.summary.status = EigenSolverStatus::converged;
    result.summary.message = failure + "; solved densely";
  }
  result.eigenvalues = Eigen::VectorXd::Zero(nev);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(n, nev);
  const Eigen::Index got = std::min<Eigen::Index>(values.size(), nev);
  result.eigenvalues.head(got) = values.head(got);
  v.leftCols(got) = vectors.leftCols(got);
  fix_column_signs(v);
  result.embedding.resize(n, nev);
  for (Eigen::Index m = 0; m < nev; ++m) {
    result.embedding.col(m) = v.col(m) * std::sqrt(std::max(0.0, result.eigenvalues[m]));
  }
  return result;
}

}  // namespace mv::internal
