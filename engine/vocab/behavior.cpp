#include "engine/vocab/behavior.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mv {

std::vector<Behavior> behaviors_from_labels(const std::vector<int>& behavior_of, int behavior_count,
                                            const std::vector<int>& primitive_of) {
  if (behavior_of.size() != primitive_of.size()) {
    throw std::invalid_argument("behaviors_from_labels: " + std::to_string(behavior_of.size()) + " behavior labels but " +
                                std::to_string(primitive_of.size()) + " primitive labels");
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
  const auto end_of_a = a.segment((frames - 1) * dofs, dofs).cast<double>();
  const auto start_of_b = b.segment(0, dofs).cast<double>();
  return std::sqrt((end_of_a - start_of_b).squaredNorm() / static_cast<double>(dofs));
}

Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> valid_transitions(
    const std::vector<PrimitiveModule>& modules, int frames,
    const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>& tested, const HopOptions& options) {
  const int p = static_cast<int>(modules.size());
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> valid =
      Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>::Zero(p, p);
  if (p == 0) return valid;
  const Eigen::Index dofs = modules[0].samples.cols() / frames;
  // End postures of every module's samples and start postures, as double matrices
  // (samples × dofs), so each pair is one small matrix product.
  std::vector<Eigen::MatrixXd> ends(p), starts(p);
  for (int m = 0; m < p; ++m) {
    ends[m] = modules[m].samples.rightCols(dofs).cast<double>();
    starts[m] = modules[m].samples.leftCols(dofs).cast<double>();
  }
  const double limit = options.threshold_deg * options.threshold_deg * static_cast<double>(dofs);
  tbb::parallel_for(0, p, [&](int a) {
    const Eigen::VectorXd end_norms = ends[a].rowwise().squaredNorm();
    for (int b = 0; b < p; ++b) {
      if (!tested(a, b)) continue;
      const Eigen::VectorXd start_norms = starts[b].rowwise().squaredNorm();
      const Eigen::MatrixXd cross = ends[a] * starts[b].transpose();
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < cross.rows(); ++i) {
        for (Eigen::Index j = 0; j < cross.cols(); ++j) {
          best = std::min(best, end_norms[i] + start_norms[j] - 2.0 * cross(i, j));
        }
      }
      valid(a, b) = best <= limit ? 1 : 0;
    }
  });
  return valid;
}

}  // namespace mv
