#pragma once
// Meta-level behaviors (paper §4.3): groups of primitives performed in sequence, with
// the probabilities of moving from one component primitive to the next and which of
// those moves are possible without a large hop in joint space.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "engine/vocab/primitive_module.hpp"

namespace mv {

struct Behavior {
  /// Component primitives: those sharing segments with the behavior's feature group, increasing.
  std::vector<int> components;
  /// Segments of the behavior's feature group, increasing.
  std::vector<int> segments;
};

/// Behaviors from per-segment labels of both passes.
std::vector<Behavior> behaviors_from_labels(const std::vector<int>& behavior_of, int behavior_count,
                                            const std::vector<int>& primitive_of);

/// Counts of a -> b over consecutive segments of the same stream (P × P).
/// `stream_of[i]` says which stream segment i belongs to; segments are in temporal order.
Eigen::MatrixXi transition_counts(const std::vector<int>& primitive_of, const std::vector<int>& stream_of,
                                  int primitive_count);

/// Row-normalised counts: each row sums to 1 where the primitive has successors, else 0.
Eigen::MatrixXd transition_probabilities(const Eigen::MatrixXi& counts);

struct HopOptions {
  /// Largest joint-space hop allowed at a seam: root mean square over the segment DOFs of
  /// the difference between the last frame of one motion and the first frame of the next,
  /// degrees. Consecutive real segments share their boundary posture (hop 0).
  double threshold_deg = 5.0;
  std::string Validate() const;
};

/// The hop between two postures (as many values each): RMS over DOFs of their difference,
/// each difference taken modulo whole turns (unwrapping can leave a segment's angles turns
/// away from another's in the same pose), degrees. Stops adding once the hop exceeds `limit`
/// and then returns a value above it.
template <class A, class B>
double posture_hop(const A& a, const B& b, double limit = std::numeric_limits<double>::infinity()) {
  const double most = limit * limit * static_cast<double>(a.size());
  double sum = 0.0;
  for (Eigen::Index d = 0; d < a.size() && sum <= most; ++d) {
    double difference = static_cast<double>(a[d]) - static_cast<double>(b[d]);
    if (std::abs(difference) > 180.0) difference -= 360.0 * std::round(difference / 360.0);
    sum += difference * difference;
  }
  return std::sqrt(sum / static_cast<double>(a.size()));
}

/// posture_hop between frame `last` of `a` and frame 0 of `b` (frame-major vectors of
/// `frames` × dofs values).
double hop_distance(const Eigen::Ref<const Eigen::VectorXf>& a, const Eigen::Ref<const Eigen::VectorXf>& b, int frames);

/// valid(a, b) = 1 when some sample of a ends within the hop threshold of the start of some
/// sample of b (by plain differences, without posture_hop's whole-turn allowance: the box
/// bound that settles most pairs needs them). Only the pairs with `tested(a, b) != 0` are checked (others stay 0): the
/// pairs that share a behavior or were observed, since synthesis never asks for the rest.
Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> valid_transitions(
    const std::vector<PrimitiveModule>& modules, int frames,
    const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>& tested, const HopOptions& options);

}  // namespace mv
