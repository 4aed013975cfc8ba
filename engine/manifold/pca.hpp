#pragma once
// Principal components analysis, the paper's linear baseline (§3, Fod et al.): project the
// centred points onto the top-d eigenvectors of their covariance. The covariance is applied
// implicitly (Xcᵀ·(Xc·v)/(N−1)) through Spectra's Lanczos solver when the input dimension is
// large, and formed explicitly only when it is small (≤ 64).

#include <Eigen/Core>
#include <string>

#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/mds.hpp"

namespace mv {

struct PcaOptions {
  /// Principal components kept; ≥ 1 and ≤ the input dimension.
  int dims = 2;
  /// Spectra's convergence tolerance (see MdsOptions::tolerance); in (0, 1).
  double tolerance = 1e-10;
  /// Restarts before giving up; ≥ 1.
  int max_restarts = 1000;

  std::string Validate() const;
};

struct PcaResult {
  /// N×d projections of the centred points; each column's largest-magnitude entry positive.
  Eigen::MatrixXd embedding;
  /// Variances along the components (covariance eigenvalues, divisor N − 1), descending.
  Eigen::VectorXd eigenvalues;
  /// Components as columns (D×d), unit length, signs matching `embedding`.
  Eigen::MatrixXd components;
  MdsSummary summary;
};

/// PCA of the rows of `points`. Throws std::invalid_argument on invalid options, fewer
/// than 2 points, or dims > input dimension.
PcaResult principal_components(const Eigen::Ref<const PointMatrix>& points, const PcaOptions& options = {});

}  // namespace mv
