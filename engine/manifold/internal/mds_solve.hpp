#pragma once
// The eigensolve of classical MDS for any Spectra operator (mds.cpp's steps: Spectra's
// Lanczos for the largest algebraic eigenvalues, column signs fixed, Y = V·diag(√λ₊)),
// shared by the streamed and warm-started variants.

#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/manifold/mds.hpp"

namespace mv::internal {

template <class Op>
MdsResult solve_mds(Op& op, const MdsOptions& options, const Eigen::VectorXd& start) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("MdsOptions: " + why);
  const Eigen::Index n = op.rows();
  if (n < options.dims + 2) {
    throw std::invalid_argument("classical_mds: " + std::to_string(n) + " points for " + std::to_string(options.dims) +
                                " dimensions; need at least dims + 2");
  }
  const Eigen::Index nev = options.dims;
  const Eigen::Index ncv = options.lanczos_vectors > 0 ? std::min<Eigen::Index>(options.lanczos_vectors, n)
                                                       : std::min<Eigen::Index>(std::max<Eigen::Index>(2 * nev + 1, 20), n);
  Spectra::SymEigsSolver<Op> solver(op, nev, ncv);
  const Eigen::VectorXd v0 = start.size() == n ? start : lanczos_start_vector(n);
  solver.init(v0.data());
  solver.compute(Spectra::SortRule::LargestAlge, options.max_restarts, options.tolerance, Spectra::SortRule::LargestAlge);
  MdsResult result;
  result.summary.iterations = solver.num_iterations();
  result.summary.matrix_vector_products = solver.num_operations();
  result.summary.lanczos_vectors = ncv;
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
      result.summary.status = EigenSolverStatus::numerical_issue;
      result.summary.message = "Lanczos reported a numerical issue";
      return result;
  }
  const Eigen::VectorXd values = solver.eigenvalues();
  const Eigen::MatrixXd vectors = solver.eigenvectors();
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
