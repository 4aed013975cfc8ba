#include "engine/segment/spline.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mv {
namespace {

double cubic(double x) { return 0.5 * x * x * x - 2.0 * x * x + 3.0 * x - 7.0; }

TEST(NotAKnotSpline, ReproducesACubicExactlyOnUnevenKnots) {
  for (int n : {4, 5, 9, 30}) {
    Eigen::VectorXd x(n);
    Eigen::MatrixXd y(n, 2);
    for (int i = 0; i < n; ++i) {
      x[i] = i + 0.3 * std::sin(1.7 * i);  // strictly increasing, uneven spacing
      y(i, 0) = cubic(x[i]);
      y(i, 1) = -3.0 * cubic(x[i]) + 1.0;
    }
    const NotAKnotSpline spline(x, y);
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(97, x[0], x[n - 1]);
    const Eigen::MatrixXd values = spline.evaluate(t);
    for (Eigen::Index s = 0; s < t.size(); ++s) {
      EXPECT_NEAR(values(s, 0), cubic(t[s]), 1e-9) << "n = " << n << ", t = " << t[s];
      EXPECT_NEAR(values(s, 1), -3.0 * cubic(t[s]) + 1.0, 1e-8);
    }
  }
}

TEST(NotAKnotSpline, PassesThroughEverySample) {
  const int n = 25;
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, 0, n - 1);
  Eigen::MatrixXd y(n, 1);
  for (int i = 0; i < n; ++i) y(i, 0) = std::sin(0.9 * i) + (i % 3 == 0 ? 2.0 : 0.0);  // rough data
  const NotAKnotSpline spline(x, y);
  const Eigen::MatrixXd at_knots = spline.evaluate(x);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(at_knots(i, 0), y(i, 0), 1e-12);
}

TEST(NotAKnotSpline, ThreeAndTwoSamplesGiveParabolaAndLine) {
  Eigen::VectorXd x3(3);
  x3 << 0, 1, 3;
  Eigen::MatrixXd y3(3, 1);
  for (int i = 0; i < 3; ++i) y3(i, 0) = 2 * x3[i] * x3[i] - x3[i] + 4;
  EXPECT_NEAR(NotAKnotSpline(x3, y3).evaluate(Eigen::VectorXd::Constant(1, 2.0))(0, 0), 2 * 4 - 2 + 4, 1e-12);
  Eigen::VectorXd x2(2);
  x2 << 1, 5;
  Eigen::MatrixXd y2(2, 1);
  y2 << 3, 11;
  EXPECT_NEAR(NotAKnotSpline(x2, y2).evaluate(Eigen::VectorXd::Constant(1, 2.0))(0, 0), 5.0, 1e-12);
}

TEST(NotAKnotSpline, RejectsBadKnots) {
  Eigen::VectorXd x(3);
  x << 0, 2, 1;
  EXPECT_THROW(NotAKnotSpline(x, Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  EXPECT_THROW(NotAKnotSpline(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 1)), std::invalid_argument);
}

TEST(ResampleRows, EndpointsAreTheSegmentBoundaryFrames) {
  Eigen::MatrixXd values(50, 2);
  for (int i = 0; i < 50; ++i) values.row(i) << i * i, std::cos(0.1 * i);
  const Eigen::MatrixXd r = resample_rows(values, 10, 30, 100);
  ASSERT_EQ(r.rows(), 100);
  EXPECT_NEAR(r(0, 0), 100.0, 1e-9);
  EXPECT_NEAR(r(99, 0), 900.0, 1e-9);
  EXPECT_NEAR(r(99, 1), std::cos(3.0), 1e-12);
  // x^2 is a cubic: exact in between too.
  EXPECT_NEAR(r(50, 0), std::pow(10 + 20.0 * 50 / 99, 2), 1e-8);
}

}  // namespace
}  // namespace mv
