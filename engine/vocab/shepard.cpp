#include "engine/vocab/shepard.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mv {

std::string ShepardOptions::Validate() const {
  std::ostringstream why;
  if (!(power > 0) || !std::isfinite(power)) why << "power = " << power << "; violated: power > 0";
  return why.str();
}

ShepardInterpolator::ShepardInterpolator(const Eigen::MatrixXd& coordinates, const Eigen::MatrixXf& values,
                                         const ShepardOptions& options)
    : coordinates_(coordinates), values_(values), options_(options) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("ShepardOptions: " + why);
  if (coordinates.rows() == 0 || coordinates.rows() != values.rows()) {
    throw std::invalid_argument("ShepardInterpolator: expected m >= 1 exemplars with one trajectory each; got " +
                                std::to_string(coordinates.rows()) + " coordinates and " +
                                std::to_string(values.rows()) + " trajectories");
  }
}

Eigen::VectorXd ShepardInterpolator::weights(const Eigen::VectorXd& point) const {
  const Eigen::Index m = coordinates_.rows();
  Eigen::VectorXd w(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double d = (coordinates_.row(i).transpose() - point).norm();
    if (d <= 1e-12) {  // at an exemplar (within rounding): reproduce it; avoids 1/0
      w.setZero();
      w[i] = 1.0;
      return w;
    }
    w[i] = std::pow(d, -options_.power);
  }
  return w / w.sum();
}

Eigen::VectorXf ShepardInterpolator::combine(const Eigen::VectorXd& w) const {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(values_.cols());
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (w[i] != 0.0) sum += w[i] * values_.row(i).transpose().cast<double>();
  }
  return sum.cast<float>();
}

}  // namespace mv
