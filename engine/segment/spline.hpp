#pragma once
// Cubic-spline time normalisation (paper §4.1: every segment is resampled to a fixed
// number of frames). Not-a-knot end conditions, as method-notes specifies: with four or
// more samples the spline reproduces any cubic exactly; three samples give the parabola
// through them and two the straight line.

#include <Eigen/Core>

namespace mv {

/// Spline through (x_i, y_i) for several value columns at once (one spline per column).
class NotAKnotSpline {
 public:
  /// `x` strictly increasing (size n ≥ 2); `y` is n × columns.
  NotAKnotSpline(const Eigen::VectorXd& x, const Eigen::MatrixXd& y);

  /// Values at `t` (any real; outside [x_0, x_{n-1}] the end cubics extrapolate):
  /// returns t.size() × columns.
  Eigen::MatrixXd evaluate(const Eigen::VectorXd& t) const;

 private:
  Eigen::VectorXd x_;
  Eigen::MatrixXd y_;
  Eigen::MatrixXd second_derivative_;  // n × columns
};

/// Resamples rows [first, last] (inclusive) of `values` (time × columns, one row per frame)
/// to `samples` evenly spaced times from `first` to `last`. Returns samples × columns.
Eigen::MatrixXd resample_rows(const Eigen::MatrixXd& values, int first, int last, int samples);

}  // namespace mv
