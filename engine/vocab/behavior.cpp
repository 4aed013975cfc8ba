#include "engine/vocab/behavior.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mv {

std::vector<Behavior> behaviors_from_labels(const std::vector<int>& behavior_of, int behavior_count,
                                            const std::vector<int>& primitive_of) {
  if (behavior_of.size() != primitive_of.size()) {
    throw std::invalid_argument("behaviors_from_labels: " + std::to_string(behavior_of.size()) +
                                " behavior labels but " + std::to_string(primitive_of.size()) + " primitive labels");
  }
  std::vector<std::set<int>> components(behavior_count);
  std::vector<Behavior> behaviors(behavior_count);
  for (std::size_t i = 0; i < behavior_of.size(); ++i) {
    components.at(behavior_of[i]).insert(primitive_of[i]);
    behaviors[behavior_of[i]].segments.push_back(static_cast<int>(i));
  }
  for (int b = 0; b < behavior_count; ++b) behaviors[b].components.assign(components[b].begin(), components[b].end());
  return behaviors;
}

Eigen::MatrixXi transition_counts(const std::vector<int>& primitive_of, const std::vector<int>& stream_of,
                                  int primitive_count) {
  if (primitive_of.size() != stream_of.size()) throw std::invalid_argument("transition_counts: size mismatch");
  Eigen::MatrixXi counts = Eigen::MatrixXi::Zero(primitive_count, primitive_count);
  for (std::size_t i = 1; i < primitive_of.size(); ++i) {
    if (stream_of[i] == stream_of[i - 1]) ++counts(primitive_of[i - 1], primitive_of[i]);
  }
  return counts;
}

Eigen::MatrixXd transition_probabilities(const Eigen::MatrixXi& counts) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(counts.rows(), counts.cols());
  for (Eigen::Index a = 0; a < counts.rows(); ++a) {
    const double total = counts.row(a).sum();
    if (total > 0) p.row(a) = counts.row(a).cast<double>() / total;
  }
  return p;
}

std::string HopOptions::Validate() const {
  std::ostringstream why;
  if (!(threshold_deg >= 0) || !std::isfinite(threshold_deg))
    why << "threshold_deg = " << threshold_deg << "; violated: threshold_deg >= 0";
  return why.str();
}

double hop_distance(const Eigen::Ref<const Eigen::VectorXf>& a, const Eigen::Ref<const Eigen::VectorXf>& b,
                    int frames) {
  const Eigen::Index dofs = a.size() / frames;
  return posture_hop(a.segment((frames - 1) * dofs, dofs), b.segment(0, dofs));
}

Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> valid_transitions(
    const std::vector<PrimitiveModule>& modules, int frames,
    const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>& tested, const HopOptions& options) {
  const int p = static_cast<int>(modules.size());
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> valid =
      Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>::Zero(p, p);
  if (p == 0) return valid;
  const Eigen::Index values = modules[0].exemplar_vectors.cols();
  const Eigen::Index dofs = values / frames;
  // End postures of every module's samples and start postures (samples × dofs, row-major so
  // a posture is contiguous). Only the seam postures are mixed from the exemplars, never
  // whole samples.
  using Postures = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<Postures> ends(p), starts(p);
  std::vector<Eigen::RowVectorXd> end_low(p), end_high(p), start_low(p), start_high(p);
  mv::parallel_for(0, p, [&](int m) {
    ends[m] = sample_values(modules[m], values - dofs, dofs).cast<double>();
    starts[m] = sample_values(modules[m], 0, dofs).cast<double>();
    end_low[m] = ends[m].colwise().minCoeff();
    end_high[m] = ends[m].colwise().maxCoeff();
    start_low[m] = starts[m].colwise().minCoeff();
    start_high[m] = starts[m].colwise().maxCoeff();
  });
  const double limit = options.threshold_deg * options.threshold_deg * static_cast<double>(dofs);
  mv::parallel_for(0, p, [&](int a) {
    for (int b = 0; b < p; ++b) {
      if (!tested(a, b)) continue;
      // The gap between the boxes around a's end postures and b's start postures bounds
      // every pair's distance from below: most pairs of a large behavior are settled here
      // (a behavior with 70 components has 4,900 pairs of 200 × 200 samples).
      const double gap = (start_low[b] - end_high[a]).cwiseMax(end_low[a] - start_high[b]).cwiseMax(0.0).squaredNorm();
      if (gap > limit) continue;
      // Otherwise look for one close pair, stopping at the first.
      bool found = false;
      for (Eigen::Index i = 0; i < ends[a].rows() && !found; ++i) {
        found = ((starts[b].rowwise() - ends[a].row(i)).rowwise().squaredNorm().array() <= limit).any();
      }
      valid(a, b) = found ? 1 : 0;
    }
  });
  return valid;
}

}  // namespace mv
