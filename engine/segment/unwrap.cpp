#include "engine/segment/unwrap.hpp"

#include <cmath>

namespace mv {

void unwrap_degrees(Eigen::MatrixXd& angles) {
  for (Eigen::Index c = 0; c < angles.cols(); ++c) {
    double shift = 0.0;
    for (Eigen::Index r = 1; r < angles.rows(); ++r) {
      const double raw_step = angles(r, c) + shift - angles(r - 1, c);
      shift -= 360.0 * std::round(raw_step / 360.0);
      angles(r, c) += shift;
    }
  }
}

Eigen::MatrixXd unwrapped_columns(const Motion& motion, const std::vector<int>& columns) {
  Eigen::MatrixXd angles(motion.frames.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c) {
    angles.col(static_cast<Eigen::Index>(c)) = motion.frames.col(columns[c]).cast<double>();
  }
  unwrap_degrees(angles);
  return angles;
}

}  // namespace mv
