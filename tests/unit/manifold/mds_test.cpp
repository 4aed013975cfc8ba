// Classical MDS: the implicit operator against an explicitly formed B, exact recovery of a
// planar configuration, and the largest algebraic eigenvalues of an indefinite B.

#include "engine/manifold/mds.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

GeodesicMatrix euclidean_distances(const Eigen::MatrixXd& y) {
  GeodesicMatrix d(y.rows(), y.rows());
  for (Eigen::Index i = 0; i < y.rows(); ++i)
    for (Eigen::Index j = 0; j < y.rows(); ++j) d(i, j) = static_cast<float>((y.row(i) - y.row(j)).norm());
  return d;
}

Eigen::MatrixXd explicit_b(const GeodesicMatrix& d) {
  const Eigen::Index n = d.rows();
  const Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  const Eigen::MatrixXd squared = d.cast<double>().array().square().matrix();
  return -0.5 * h * squared * h;
}

TEST(DoubleCentredSquaredDistances, AgreesWithTheExplicitMatrix) {
  for (Eigen::Index n : {40, 700}) {  // serial and parallel paths
    const PointMatrix points = test::random_points(n, 3, 21);
    const GeodesicMatrix d = euclidean_distances(points);
    const DoubleCentredSquaredDistances op(d);
    const Eigen::MatrixXd b = explicit_b(d);
    const Eigen::VectorXd x = test::random_points(n, 1, 22).col(0);
    Eigen::VectorXd y(n);
    op.perform_op(x.data(), y.data());
    const Eigen::VectorXd expected = b * x;
    EXPECT_LT((y - expected).norm(), 1e-12 * expected.norm()) << "n = " << n;
  }
}

TEST(ClassicalMds, RecoversAPlanarConfigurationExactly) {
  Eigen::MatrixXd y0 = test::random_points(60, 2, 23);
  y0.col(0) *= 3.0;  // distinct eigenvalues
  y0.rowwise() -= y0.colwise().mean();
  MdsOptions o;
  o.dims = 3;
  const MdsResult r = classical_mds(euclidean_distances(y0), o);
  ASSERT_EQ(r.summary.status, EigenSolverStatus::converged) << r.summary.message;
  EXPECT_GT(r.summary.matrix_vector_products, 0);
  // Eigenvalues of B = Y0·Y0ᵀ are those of Y0ᵀ·Y0, then 0.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(y0.transpose() * y0);
  EXPECT_NEAR(r.eigenvalues[0], gram.eigenvalues()[1], 1e-5 * gram.eigenvalues()[1]);
  EXPECT_NEAR(r.eigenvalues[1], gram.eigenvalues()[0], 1e-5 * gram.eigenvalues()[1]);
  EXPECT_LT(std::abs(r.eigenvalues[2]), 1e-5 * gram.eigenvalues()[1]);
  const Eigen::MatrixXd aligned = test::procrustes_align(r.embedding.leftCols(2), y0);
  EXPECT_LT((aligned - y0).cwiseAbs().maxCoeff(), 1e-5 * test::extent(y0));
  // Sign convention: each column's largest-magnitude entry is positive.
  for (Eigen::Index c = 0; c < 2; ++c) {
    Eigen::Index at;
    r.embedding.col(c).cwiseAbs().maxCoeff(&at);
    EXPECT_GT(r.embedding(at, c), 0.0);
  }
}

// Collinear points: B has rank 1, so its Krylov space is invariant after two steps, where
// Spectra 1.0's Lanczos returns a wrong "converged" pair (yixuan/spectra#159). The result
// must be right (checked residual, dense fallback), or an honest numerical_issue status.
TEST(ClassicalMds, CollinearPointsGiveTheirCentredCoordinateOrAnHonestStatus) {
  for (const Eigen::Index n : {Eigen::Index{40}, Eigen::Index{300}, Eigen::Index{1600}}) {
    for (const int dims : {1, 2}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", dims = " + std::to_string(dims));
      Eigen::MatrixXd y0 = Eigen::MatrixXd::Zero(n, 2);
      y0.col(0) = Eigen::VectorXd::LinSpaced(n, -3.0, 5.0);
      y0.rowwise() -= y0.colwise().mean();
      MdsOptions o;
      o.dims = dims;
      const MdsResult r = classical_mds(euclidean_distances(y0), o);
      if (r.summary.status == EigenSolverStatus::numerical_issue) {
        EXPECT_GT(n, 1500) << "small problems are solved densely when Lanczos fails";
        EXPECT_FALSE(r.summary.message.empty());
        continue;
      }
      ASSERT_EQ(r.summary.status, EigenSolverStatus::converged) << r.summary.message;
      const double expected = y0.col(0).squaredNorm();
      EXPECT_NEAR(r.eigenvalues[0], expected, 1e-6 * expected);
      if (dims == 2) {
        EXPECT_LT(std::abs(r.eigenvalues[1]), 1e-6 * expected);
      }
      const double sign = r.embedding(n - 1, 0) > 0 ? 1.0 : -1.0;
      EXPECT_LT((sign * r.embedding.col(0) - y0.col(0)).cwiseAbs().maxCoeff(), 1e-6 * 8.0);
    }
  }
}

TEST(ClassicalMds, FindsTheLargestAlgebraicEigenvaluesOfAnIndefiniteMatrix) {
  // Shortest-path distances on a cycle of 50 with uneven edge lengths (even ones would
  // give repeated eigenvalues, which one Krylov space cannot resolve) are not Euclidean:
  // B has negative eigenvalues of large magnitude, which LargestMagn would have returned.
  const Eigen::Index n = 50;
  std::vector<double> position(n + 1, 0.0);
  for (Eigen::Index i = 0; i < n; ++i) position[i + 1] = position[i] + 1.0 + 0.5 * std::sin(1.7 * i);
  const double circumference = position[n];
  GeodesicMatrix d(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double along = std::abs(position[i] - position[j]);
      d(i, j) = static_cast<float>(std::min(along, circumference - along));
    }
  MdsOptions o;
  o.dims = 4;
  const MdsResult r = classical_mds(d, o);
  ASSERT_EQ(r.summary.status, EigenSolverStatus::converged);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(explicit_b(d));
  ASSERT_LT(dense.eigenvalues()[0], -1.0);  // indefinite indeed
  for (int m = 0; m < 4; ++m) {
    EXPECT_NEAR(r.eigenvalues[m], dense.eigenvalues()[n - 1 - m], 1e-8 * dense.eigenvalues()[n - 1]);
  }
}

TEST(ClassicalMds, ValidatesOptionsAndSize) {
  MdsOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.dims = 0;
  EXPECT_EQ(o.Validate(), "dims = 0; violated: dims >= 1");
  o = {};
  o.lanczos_vectors = 2;
  EXPECT_EQ(o.Validate(), "lanczos_vectors = 2; violated: lanczos_vectors == 0 or lanczos_vectors > dims");
  o = {};
  o.tolerance = 0;
  EXPECT_EQ(o.Validate(), "tolerance = 0; violated: 0 < tolerance < 1");
  EXPECT_THROW(classical_mds(GeodesicMatrix::Zero(3, 3), MdsOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
