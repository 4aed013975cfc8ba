#include "engine/skeleton/euler_angles.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mv {

namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

/// `angle` plus the whole number of turns that brings it within 180 of `reference`.
double nearest_turn(double angle, double reference) { return angle + 360.0 * std::round((reference - angle) / 360.0); }

}  // namespace

double wrapped_degrees(double degrees) {
  const double wrapped = degrees - 360.0 * std::ceil((degrees - 180.0) / 360.0);
  // Rounding can land on -180 itself: the same angle is 180.
  return wrapped <= -180.0 ? wrapped + 360.0 : wrapped;
}

Eigen::Vector3d euler_angles_from_matrix(const Eigen::Matrix3d& m, const RotationOrder& axes) {
  const int i = axes[0];
  const int j = axes[1];
  const int k = axes[2];
  if (i < 0 || i > 2 || j < 0 || j > 2 || k < 0 || k > 2 || i == j || j == k || i == k) {
    throw std::invalid_argument("euler_angles_from_matrix: axes = (" + std::to_string(i) + ", " + std::to_string(j) +
                                ", " + std::to_string(k) + "); violated: axes is a permutation of (0, 1, 2)");
  }
  // With s = +1 for the cyclic orders (XYZ, YZX, ZXY) and -1 otherwise, expanding
  // R_i(a) R_j(b) R_k(c) gives m(i,k) = s sin b, m(i,i) = cos b cos c, m(i,j) = -s cos b sin c,
  // m(k,k) = cos a cos b, m(j,k) = -s sin a cos b.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double cos_b = std::hypot(m(i, i), m(i, j));
  const double b = std::atan2(s * m(i, k), cos_b);
  double a = 0.0;
  double c = 0.0;
  if (cos_b > 1e-12) {
    a = std::atan2(-s * m(j, k), m(k, k));
    c = std::atan2(-s * m(i, j), m(i, i));
  } else {
    // Gimbal lock: with c = 0, column j of m is R_i(a) e_j = cos a e_j + s sin a e_k.
    a = std::atan2(s * m(k, j), m(j, j));
  }
  return Eigen::Vector3d(a, b, c) * kDegreesPerRadian;
}

Eigen::Vector3d euler_angles_near(const Eigen::Matrix3d& rotation, const RotationOrder& axes,
                                  const Eigen::Vector3d& previous) {
  const Eigen::Vector3d first = euler_angles_from_matrix(rotation, axes);
  const Eigen::Vector3d second(first[0] + 180.0, 180.0 - first[1], first[2] + 180.0);
  Eigen::Vector3d best = first;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& candidate : {first, second}) {
    Eigen::Vector3d shifted;
    for (int a = 0; a < 3; ++a) shifted[a] = nearest_turn(candidate[a], previous[a]);
    const double distance = (shifted - previous).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = shifted;
    }
  }
  return best;
}

}  // namespace mv
