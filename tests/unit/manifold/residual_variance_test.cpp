// Residual variance against a direct two-pass computation of 1 − r² over all pairs, and
// its two limits: 0 for a perfect embedding, larger when dimensions are missing.

#include "engine/manifold/residual_variance.hpp"

#include <gtest/gtest.h>

#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

double direct(const PointMatrix& x, const Eigen::MatrixXd& y, Eigen::Index dims) {
  std::vector<double> dx, dy;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = i + 1; j < x.rows(); ++j) {
      dx.push_back((x.row(i) - x.row(j)).norm());
      dy.push_back((y.row(i).head(dims) - y.row(j).head(dims)).norm());
    }
  const double r = test::pearson(dx, dy);
  return 1.0 - r * r;
}

TEST(ResidualVariance, MatchesADirectComputationPerDimension) {
  const PointMatrix x = test::random_points(300, 5, 31);
  Eigen::MatrixXd y = x.leftCols(3);
  y.col(2) *= 0.3;
  y += 0.05 * Eigen::MatrixXd(test::random_points(300, 3, 32));
  const Eigen::VectorXd rv = residual_variance_euclidean(x, y);
  ASSERT_EQ(rv.size(), 3);
  for (Eigen::Index m = 0; m < 3; ++m) EXPECT_NEAR(rv[m], direct(x, y, m + 1), 1e-10);
  EXPECT_GT(rv[0], rv[1]);
  EXPECT_GT(rv[1], rv[2]);

  GeodesicMatrix d(300, 300);
  for (Eigen::Index i = 0; i < 300; ++i)
    for (Eigen::Index j = 0; j < 300; ++j) d(i, j) = static_cast<float>((x.row(i) - x.row(j)).norm());
  const Eigen::VectorXd from_matrix = residual_variance(d, y);
  for (Eigen::Index m = 0; m < 3; ++m) EXPECT_NEAR(from_matrix[m], rv[m], 1e-6);
}

TEST(ResidualVariance, IsZeroForAnIsometricEmbedding) {
  const PointMatrix x = test::random_points(100, 2, 33);
  Eigen::Matrix2d rotation;
  rotation << 0.6, -0.8, 0.8, 0.6;
  const Eigen::MatrixXd y = x * rotation;
  const Eigen::VectorXd rv = residual_variance_euclidean(x, y);
  EXPECT_LT(rv[1], 1e-12);
  EXPECT_GT(rv[0], 0.05);
}

}  // namespace
}  // namespace mv
