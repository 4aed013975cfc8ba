#include "engine/manifold/pca.hpp"

#include <Eigen/Eigenvalues>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <stdexcept>

#include "engine/manifold/internal/format.hpp"

namespace mv {

namespace {

/// y = Xcᵀ·(Xc·x)/(N − 1): the covariance applied without forming it.
class CovarianceProduct {
 public:
  using Scalar = double;
  explicit CovarianceProduct(const PointMatrix& centred) : centred_(centred) {}
  Eigen::Index rows() const { return centred_.cols(); }
  Eigen::Index cols() const { return centred_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, centred_.cols());
    Eigen::Map<Eigen::VectorXd> y(y_out, centred_.cols());
    const Eigen::VectorXd projected = centred_ * x;
    y.noalias() = centred_.transpose() * projected;
    y /= static_cast<double>(centred_.rows() - 1);
  }

 private:
  const PointMatrix& centred_;
};

constexpr Eigen::Index kDenseLimit = 64;

}  // namespace

std::string PcaOptions::Validate() const {
  if (dims < 1) return "dims = " + std::to_string(dims) + "; violated: dims >= 1";
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    return "tolerance = " + internal::format_number(tolerance) + "; violated: 0 < tolerance < 1";
  }
  if (max_restarts < 1) {
    return "max_restarts = " + std::to_string(max_restarts) + "; violated: max_restarts >= 1";
  }
  return "";
}

PcaResult principal_components(const Eigen::Ref<const PointMatrix>& points, const PcaOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("PcaOptions: " + why);
  }
  const Eigen::Index n = points.rows();
  const Eigen::Index dims = points.cols();
  if (n < 2) {
    throw std::invalid_argument("principal_components: " + std::to_string(n) + " points; need at least 2");
  }
  if (options.dims > dims) {
    throw std::invalid_argument("principal_components: dims = " + std::to_string(options.dims) +
                                " exceeds the input dimension " + std::to_string(dims));
  }
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(dims);
  for (Eigen::Index i = 0; i < n; ++i) mean += points.row(i);
  mean /= static_cast<double>(n);
  const PointMatrix centred = points.rowwise() - mean;
  const Eigen::Index nev = options.dims;

  PcaResult result;
  Eigen::MatrixXd components;
  if (dims <= kDenseLimit || nev >= dims - 1) {
    const Eigen::MatrixXd covariance = (centred.transpose() * centred) / static_cast<double>(n - 1);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
    // Ascending order: take the last nev, reversed.
    result.eigenvalues = solver.eigenvalues().tail(nev).reverse();
    components = solver.eigenvectors().rightCols(nev).rowwise().reverse();
    result.summary.status = EigenSolverStatus::converged;
    result.summary.message.clear();
    result.summary.iterations = 0;
    result.summary.matrix_vector_products = 0;
    result.summary.lanczos_vectors = 0;
  } else {
    CovarianceProduct op(centred);
    const Eigen::Index ncv = std::min<Eigen::Index>(std::max<Eigen::Index>(2 * nev + 1, 20), dims);
    Spectra::SymEigsSolver<CovarianceProduct> solver(op, nev, ncv);
    const Eigen::VectorXd start = internal::lanczos_start_vector(dims);
    solver.init(start.data());
    solver.compute(Spectra::SortRule::LargestAlge, options.max_restarts, options.tolerance,
                   Spectra::SortRule::LargestAlge);
    result.summary.iterations = solver.num_iterations();
    result.summary.matrix_vector_products = solver.num_operations();
    result.summary.lanczos_vectors = ncv;
    if (solver.info() != Spectra::CompInfo::Successful) {
      result.summary.status = EigenSolverStatus::not_converged;
      result.summary.message = "Lanczos did not converge for PCA";
      return result;
    }
    result.summary.status = EigenSolverStatus::converged;
    result.summary.message.clear();
    result.eigenvalues = solver.eigenvalues();
    components = solver.eigenvectors();
  }
  result.embedding = centred * components;
  // Signs from the embedding (as for MDS), carried over to the components.
  for (Eigen::Index c = 0; c < nev; ++c) {
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < n; ++i) {
      if (std::abs(result.embedding(i, c)) > std::abs(result.embedding(best, c))) best = i;
    }
    if (result.embedding(best, c) < 0) {
      result.embedding.col(c) = -result.embedding.col(c);
      components.col(c) = -components.col(c);
    }
  }
  result.components = std::move(components);
  return result;
}

}  // namespace mv
