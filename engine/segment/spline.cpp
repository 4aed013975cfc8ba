#include "engine/segment/spline.hpp"

#include <stdexcept>
#include <string>

namespace mv {

NotAKnotSpline::NotAKnotSpline(const Eigen::VectorXd& x, const Eigen::MatrixXd& y) : x_(x), y_(y) {
  const Eigen::Index n = x.size();
  if (n < 2 || y.rows() != n) {
    throw std::invalid_argument("NotAKnotSpline: need n >= 2 knots and y with n rows; got n = " + std::to_string(n) +
                                ", y rows = " + std::to_string(y.rows()));
  }
  for (Eigen::Index i = 1; i < n; ++i) {
    if (!(x[i] > x[i - 1])) throw std::invalid_argument("NotAKnotSpline: x must be strictly increasing");
  }
  second_derivative_ = Eigen::MatrixXd::Zero(n, y.cols());
  if (n == 2) return;  // straight line: all second derivatives zero
  Eigen::VectorXd h = x.tail(n - 1) - x.head(n - 1);
  if (n == 3) {
    // The parabola through three points has one constant second derivative.
    const Eigen::RowVectorXd slope0 = (y.row(1) - y.row(0)) / h[0];
    const Eigen::RowVectorXd slope1 = (y.row(2) - y.row(1)) / h[1];
    const Eigen::RowVectorXd curvature = 2.0 * (slope1 - slope0) / (h[0] + h[1]);
    second_derivative_.rowwise() = curvature;
    return;
  }
  // Unknowns M_1 .. M_{n-2}; M_0 and M_{n-1} follow from the not-a-knot conditions
  // (third derivative continuous at x_1 and x_{n-2}). The system stays tridiagonal.
  const Eigen::Index m = n - 2;
  Eigen::VectorXd sub(m), diag(m), super(m);
  Eigen::MatrixXd rhs(m, y.cols());
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index i = k + 1;
    sub[k] = h[i - 1];
    diag[k] = 2.0 * (h[i - 1] + h[i]);
    super[k] = h[i];
    rhs.row(k) = 6.0 * ((y.row(i + 1) - y.row(i)) / h[i] - (y.row(i) - y.row(i - 1)) / h[i - 1]);
  }
  // M_0 = ((h0 + h1) M_1 - h0 M_2) / h1
  diag[0] += h[0] * (h[0] + h[1]) / h[1];
  super[0] -= h[0] * h[0] / h[1];
  // M_{n-1} = ((h_{n-2} + h_{n-3}) M_{n-2} - h_{n-2} M_{n-3}) / h_{n-3}
  const double ha = h[n - 3], hb = h[n - 2];
  diag[m - 1] += hb * (ha + hb) / ha;
  sub[m - 1] -= hb * hb / ha;
  // Thomas algorithm (the matrix is diagonally dominant for the spacings we use).
  for (Eigen::Index k = 1; k < m; ++k) {
    const double w = sub[k] / diag[k - 1];
    diag[k] -= w * super[k - 1];
    rhs.row(k) -= w * rhs.row(k - 1);
  }
  Eigen::MatrixXd interior(m, y.cols());
  interior.row(m - 1) = rhs.row(m - 1) / diag[m - 1];
  for (Eigen::Index k = m - 2; k >= 0; --k) {
    interior.row(k) = (rhs.row(k) - super[k] * interior.row(k + 1)) / diag[k];
  }
  second_derivative_.middleRows(1, m) = interior;
  second_derivative_.row(0) = ((h[0] + h[1]) * interior.row(0) - h[0] * interior.row(1)) / h[1];
  second_derivative_.row(n - 1) = ((ha + hb) * interior.row(m - 1) - hb * interior.row(m - 2)) / ha;
}

Eigen::MatrixXd NotAKnotSpline::evaluate(const Eigen::VectorXd& t) const {
  const Eigen::Index n = x_.size();
  Eigen::MatrixXd out(t.size(), y_.cols());
  Eigen::Index interval = 0;
  for (Eigen::Index s = 0; s < t.size(); ++s) {
    // Samples are usually increasing: walk forward, restart when they are not.
    if (interval > 0 && t[s] < x_[interval]) interval = 0;
    while (interval < n - 2 && t[s] > x_[interval + 1]) ++interval;
    const Eigen::Index i = interval;
    const double h = x_[i + 1] - x_[i];
    const double a = (x_[i + 1] - t[s]) / h;
    const double b = (t[s] - x_[i]) / h;
    out.row(s) =
        a * y_.row(i) + b * y_.row(i + 1) +
        ((a * a * a - a) * second_derivative_.row(i) + (b * b * b - b) * second_derivative_.row(i + 1)) * (h * h / 6.0);
  }
  return out;
}

Eigen::MatrixXd resample_rows(const Eigen::MatrixXd& values, int first, int last, int samples) {
  if (first < 0 || last >= values.rows() || last <= first || samples < 2) {
    throw std::invalid_argument("resample_rows: need 0 <= first < last < rows and samples >= 2; got first = " +
                                std::to_string(first) + ", last = " + std::to_string(last) +
                                ", rows = " + std::to_string(values.rows()) + ", samples = " + std::to_string(samples));
  }
  const int n = last - first + 1;
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, first, last);
  const NotAKnotSpline spline(x, values.middleRows(first, n));
  return spline.evaluate(Eigen::VectorXd::LinSpaced(samples, first, last));
}

}  // namespace mv
