#pragma once
// The arithmetic of forward kinematics, shared by the general forward_kinematics() and the
// compiled chain (kinematic_chain.hpp), so that both give bit-identical poses.
//
// Why explicit products instead of Eigen's: for a 3×3 Matrix3d (not a multiple of the
// SSE2 packet) Eigen picks per entry between a packet path, ((a0·b0 + a1·b1) + a2·b2), and
// a scalar reduction, (a0·b0 + (a1·b1 + a2·b2)), by the run-time alignment of the
// destination or temporary, so the last bit of a pose depended on where the Pose happened to
// live in memory. Here every entry is summed left to right, wherever it is stored.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace mv::skeleton_detail {

// r = r * R_axis(degrees) as column operations: a rotation about one axis mixes only the
// other two columns (one sin/cos per channel, 12 multiplications instead of 27). The
// skipped terms of the full product are exact zeros, so the result is the same.
inline void post_rotate(Eigen::Matrix3d& r, int axis, double degrees) {
  const double radians = degrees * std::numbers::pi / 180.0;
  const double c = std::cos(radians);
  const double s = std::sin(radians);
  const int a = (axis + 1) % 3;
  const int b = (axis + 2) % 3;
  const Eigen::Vector3d col_a = r.col(a);
  const Eigen::Vector3d col_b = r.col(b);
  r.col(a) = c * col_a + s * col_b;
  r.col(b) = c * col_b - s * col_a;
}

/// a · b, entries summed left to right.
inline Eigen::Matrix3d multiply(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  Eigen::Matrix3d out;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) out(r, c) = a(r, 0) * b(0, c) + a(r, 1) * b(1, c) + a(r, 2) * b(2, c);
  }
  return out;
}

/// a · bᵀ, entries summed left to right.
inline Eigen::Matrix3d multiply_transposed(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  Eigen::Matrix3d out;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) out(r, c) = a(r, 0) * b(c, 0) + a(r, 1) * b(c, 1) + a(r, 2) * b(c, 2);
  }
  return out;
}

/// p + a · v, the product summed left to right, then added to p.
inline Eigen::Vector3d transform(const Eigen::Vector3d& p, const Eigen::Matrix3d& a, const Eigen::Vector3d& v) {
  Eigen::Vector3d out;
  for (int r = 0; r < 3; ++r) out[r] = p[r] + (a(r, 0) * v[0] + a(r, 1) * v[1] + a(r, 2) * v[2]);
  return out;
}

/// Local rotation C · R · Cᵀ of a joint with fixed axis C and channel rotation R.
inline Eigen::Matrix3d conjugate(const Eigen::Matrix3d& axis, const Eigen::Matrix3d& r) {
  return multiply_transposed(multiply(axis, r), axis);
}

}  // namespace mv::skeleton_detail
