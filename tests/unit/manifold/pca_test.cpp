// PCA against a dense eigendecomposition of the explicit covariance, on both solver paths.

#include "engine/manifold/pca.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

void expect_pca_matches_dense(const PointMatrix& points, int dims) {
  PcaOptions o;
  o.dims = dims;
  const PcaResult r = principal_components(points, o);
  ASSERT_EQ(r.summary.status, EigenSolverStatus::converged);
  const PointMatrix centred = points.rowwise() - points.colwise().mean();
  const Eigen::MatrixXd cov = centred.transpose() * centred / double(points.rows() - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(cov);
  const Eigen::Index d = points.cols();
  for (int m = 0; m < dims; ++m) {
    const double expected = dense.eigenvalues()[d - 1 - m];
    EXPECT_NEAR(r.eigenvalues[m], expected, 1e-9 * dense.eigenvalues()[d - 1]);
    // Projections onto the same axis, up to sign.
    const Eigen::VectorXd axis = dense.eigenvectors().col(d - 1 - m);
    const Eigen::VectorXd projected = centred * axis;
    const double sign = projected.dot(r.embedding.col(m)) < 0 ? -1.0 : 1.0;
    EXPECT_LT((sign * projected - r.embedding.col(m)).cwiseAbs().maxCoeff(), 1e-7 * projected.cwiseAbs().maxCoeff());
  }
}

PointMatrix anisotropic(Eigen::Index n, Eigen::Index dims, unsigned seed) {
  PointMatrix p = test::random_points(n, dims, seed);
  for (Eigen::Index c = 0; c < dims; ++c) p.col(c) *= 1.0 / (1.0 + double(c));
  p.array() += 7.0;
  return p;
}

TEST(Pca, SmallDimensionUsesTheDenseSolver) { expect_pca_matches_dense(anisotropic(200, 5, 41), 3); }

TEST(Pca, LargeDimensionUsesLanczos) {
  const PointMatrix p = anisotropic(150, 200, 42);
  PcaOptions o;
  o.dims = 2;
  EXPECT_GT(principal_components(p, o).summary.matrix_vector_products, 0);
  expect_pca_matches_dense(p, 2);
}

TEST(Pca, PointsOnALineHaveOneComponent) {
  PointMatrix p(20, 3);
  for (int i = 0; i < 20; ++i) p.row(i) << i, 2.0 * i, -2.0 * i;  // direction (1, 2, −2)/3
  const PcaResult r = principal_components(p, PcaOptions{});
  // Variance along the line: 9 × var(0..19) = 9 × 35.
  EXPECT_NEAR(r.eigenvalues[0], 9.0 * 35.0, 1e-9);
  EXPECT_NEAR(r.eigenvalues[1], 0.0, 1e-9);
  EXPECT_THROW(principal_components(p.leftCols(1), PcaOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
