#pragma once
// The hours-scale designed data, shared by bench_hours and bench_landmark_variants:
// trajectories across a swiss roll (tests/unit/manifold/hours_scale_test.cpp's design),
// sampled about evenly along and across it, and the st options they are embedded with
// (WTN + CTN, k = 8, c_atn < 0).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "engine/manifold/st_isomap.hpp"

namespace mv::perf {

struct Roll {
  PointMatrix points;
  std::vector<Eigen::Index> starts;
};

/// `sequences` trajectories of `samples` points. `height` 0: spacing ≈ 1 along and across
/// (the arc length of the spiral from t = 1.5π to 4.5π is ≈ 88.5).
inline Roll swiss_roll_paths(int sequences, int samples, unsigned seed, double height = 0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  const double along = 1.5 * std::numbers::pi;
  if (height <= 0) height = 88.5 * (sequences - 1) / std::max(1, samples - 1);
  Roll roll;
  roll.points.resize(static_cast<Eigen::Index>(sequences) * samples, 3);
  for (int q = 0; q < sequences; ++q) {
    if (q > 0) roll.starts.push_back(static_cast<Eigen::Index>(q) * samples);
    const double y = height * q / std::max(1, sequences - 1) + jitter(rng);
    for (int i = 0; i < samples; ++i) {
      const double t = along * (1.0 + 2.0 * (i + 0.5 * jitter(rng)) / (samples - 1));
      const Eigen::Index r = static_cast<Eigen::Index>(q) * samples + i;
      roll.points(r, 0) = t * std::cos(t) + jitter(rng);
      roll.points(r, 1) = y;
      roll.points(r, 2) = t * std::sin(t) + jitter(rng);
    }
  }
  return roll;
}

inline StIsomapOptions roll_options() {
  StIsomapOptions o;
  o.k = 8;
  o.c_atn = -1;
  o.c_ctn = 100;
  o.dims = 2;
  o.join_components = true;
  o.residual_variance = false;
  return o;
}

}  // namespace mv::perf
