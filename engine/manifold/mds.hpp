#pragma once
// Classical MDS of a distance matrix S (Isomap step 3): the top-d eigenpairs of
// B = −½·H·S²·H, H = I − 11ᵀ/N, embedding Y = V·diag(√λ) (negative eigenvalues clipped to 0).
// B is never formed: DoubleCentredSquaredDistances applies it to a vector (a Spectra
// operator), and Spectra's Lanczos solver (SymEigsSolver) finds the eigenpairs. B can be
// indefinite for geodesic distances, so the solver asks for the largest *algebraic*
// eigenvalues, not the largest magnitude.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "engine/manifold/matrix_types.hpp"

namespace mv {

/// The Spectra operator y = B·x = −½·H·(S∘S)·H·x for a symmetric distance matrix S held by
/// reference (not copied; only its upper triangle is read, so S must be exactly symmetric
/// with a zero diagonal, as geodesic_distances() returns it). perform_op centres x,
/// multiplies by the squared distances (squared on the fly, summed in double, in parallel
/// over fixed row ranges, so the result is identical for any thread count), centres and
/// scales by −½. Memory beyond S: kParts·N doubles of scatter buffers.
class DoubleCentredSquaredDistances {
 public:
  using Scalar = double;

  explicit DoubleCentredSquaredDistances(const Eigen::Ref<const GeodesicMatrix>& distances);

  Eigen::Index rows() const { return distances_.rows(); }
  Eigen::Index cols() const { return distances_.cols(); }
  void perform_op(const double* x_in, double* y_out) const;

 private:
  /// Row ranges of the upper triangle, each with its own scatter buffer: the product's
  /// parallelism (fixed, so the result does not depend on the thread count).
  static constexpr Eigen::Index kParts = 16;

  Eigen::Ref<const GeodesicMatrix> distances_;
  mutable std::vector<double> scattered_;  // perform_op's workspace (Spectra calls it serially)
};

enum class EigenSolverStatus {
  /// Not run yet.
  not_run,
  /// All requested eigenpairs converged.
  converged,
  /// Spectra stopped at max_restarts before all converged; the result is its best estimate.
  not_converged,
  /// Spectra reported a numerical failure.
  numerical_issue,
};
std::string_view to_string(EigenSolverStatus status);

struct MdsOptions {
  /// Embedding dimensions d; ≥ 1 and < number of points − 1.
  int dims = 2;
  /// Lanczos basis size (Spectra's ncv); 0 = automatic, max(2·dims + 1, 20) capped by N.
  /// Larger converges in fewer restarts but costs memory N·ncv.
  int lanczos_vectors = 0;
  /// Restarts of the implicitly restarted Lanczos method before giving up; ≥ 1.
  int max_restarts = 1000;
  /// Convergence test of Spectra (tol): a Ritz pair is accepted when its residual
  /// ‖B·v − λ·v‖ ≤ tolerance·|λ|; the eigenvector error is then about tolerance·|λ|/gap to
  /// the next eigenvalue. In (0, 1); Spectra's default.
  double tolerance = 1e-10;

  std::string Validate() const;
};

struct MdsSummary {
  EigenSolverStatus status = EigenSolverStatus::not_run;
  std::string message = "was not called";
  /// Restarts used (Spectra's num_iterations); −1 = not run.
  Eigen::Index iterations = -1;
  /// Products B·x (Spectra's num_operations); −1 = not run.
  Eigen::Index matrix_vector_products = -1;
  /// Lanczos basis size used; −1 = not run.
  Eigen::Index lanczos_vectors = -1;
};

struct MdsResult {
  /// N×d, column m = √λ_m · v_m; the sign of v_m makes its largest-magnitude entry positive
  /// (first such entry on ties), as scikit-learn's svd_flip does.
  Eigen::MatrixXd embedding;
  /// λ_1 ≥ … ≥ λ_d of B, unclipped.
  Eigen::VectorXd eigenvalues;
  MdsSummary summary;
};

/// Classical MDS of the symmetric distance matrix `distances`. Deterministic: a fixed
/// start vector. Throws std::invalid_argument on invalid options or too few points.
MdsResult classical_mds(const Eigen::Ref<const GeodesicMatrix>& distances, const MdsOptions& options = {});

namespace internal {
/// Flips each column so that its largest-magnitude entry (first on ties) is positive.
void fix_column_signs(Eigen::MatrixXd& columns);
/// A fixed, centred start vector for Lanczos: deterministic, not orthogonal to anything
/// in particular.
Eigen::VectorXd lanczos_start_vector(Eigen::Index n);
}  // namespace internal

}  // namespace mv
