#include "engine/vocab/shepard.hpp"

#include <gtest/gtest.h>

namespace mv {
namespace {

TEST(Shepard, ExactAtExemplarsAndInverseDistanceBetween) {
  Eigen::MatrixXd coords(3, 2);
  coords << 0, 0, 2, 0, 0, 4;
  Eigen::MatrixXf values(3, 2);
  values << 1, 10, 3, 20, 5, 30;
  const ShepardInterpolator shepard(coords, values, ShepardOptions{2.0});
  for (int e = 0; e < 3; ++e) EXPECT_TRUE(shepard.interpolate(coords.row(e).transpose()) == values.row(e).transpose());
  // At (1, 0): distances 1, 1, sqrt(17); weights ∝ 1, 1, 1/17.
  const Eigen::VectorXd w = shepard.weights(Eigen::Vector2d(1, 0));
  const double total = 2.0 + 1.0 / 17;
  EXPECT_NEAR(w[0], 1 / total, 1e-12);
  EXPECT_NEAR(w[2], (1.0 / 17) / total, 1e-12);
  EXPECT_NEAR(shepard.interpolate(Eigen::Vector2d(1, 0))[0], (1 + 3 + 5.0 / 17) / total, 1e-6);
}

TEST(Shepard, HigherPowerFavoursTheNearestExemplar) {
  Eigen::MatrixXd coords(2, 1);
  coords << 0, 1;
  Eigen::MatrixXf values(2, 1);
  values << 0, 1;
  const Eigen::VectorXd point = Eigen::VectorXd::Constant(1, 0.25);
  const double p1 = ShepardInterpolator(coords, values, {1.0}).interpolate(point)[0];
  const double p4 = ShepardInterpolator(coords, values, {4.0}).interpolate(point)[0];
  EXPECT_NEAR(p1, 0.25, 1e-6);  // weights 4 and 4/3 -> 0.25
  EXPECT_LT(p4, p1);
}

TEST(Shepard, RejectsBadInput) {
  Eigen::MatrixXd coords(2, 1);
  Eigen::MatrixXf values(3, 1);
  EXPECT_THROW(ShepardInterpolator(coords, values), std::invalid_argument);
  Eigen::MatrixXf two(2, 1);
  EXPECT_THROW(ShepardInterpolator(coords, two, {0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
