#include "engine/cluster/sweep_and_prune.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "engine/numeric/disjoint_sets.hpp"

namespace mv {

namespace {

std::string violation(std::string_view field, double value, std::string_view condition) {
  std::ostringstream out;
  out << field << " = " << value << "; violated: " << condition;
  return out.str();
}

// Point indices sorted by coordinate `dim`, ties by index.
std::vector<int> sorted_by(const Eigen::MatrixXd& points, int dim) {
  std::vector<int> order(static_cast<std::size_t>(points.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return points(a, dim) < points(b, dim); });
  return order;
}

// Pairs (i < j in sorted order) with x_j - x_i < sep. fl(x_j - x_i) is monotone in x_j and
// in -x_i, so the end of each window never moves back: two pointers, O(N).
std::int64_t overlapping_intervals(const Eigen::MatrixXd& points, int dim, const std::vector<int>& order, double sep) {
  const auto n = static_cast<std::int64_t>(order.size());
  std::int64_t count = 0;
  std::int64_t end = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    end = std::max(end, i + 1);
    const double start = points(order[i], dim);
    while (end < n && points(order[end], dim) - start < sep) ++end;
    count += end - i - 1;
  }
  return count;
}

}  // namespace

std::string_view to_string(SeparationMode mode) { return mode == SeparationMode::relative ? "relative" : "absolute"; }

std::optional<SeparationMode> separation_mode_from_string(std::string_view name) {
  if (name == "relative") return SeparationMode::relative;
  if (name == "absolute") return SeparationMode::absolute;
  return std::nullopt;
}

std::string SweepAndPruneOptions::Validate() const {
  if (mode != SeparationMode::relative && mode != SeparationMode::absolute) {
    return violation("mode", static_cast<int>(mode), "mode is relative or absolute");
  }
  if (mode == SeparationMode::relative) {
    if (!(relative_separation > 0)) {
      return violation("relative_separation", relative_separation, "relative_separation > 0");
    }
    if (!std::isfinite(relative_separation)) {
      return violation("relative_separation", relative_separation, "relative_separation is finite");
    }
  } else {
    if (!(absolute_separation > 0)) {
      return violation("absolute_separation", absolute_separation, "absolute_separation > 0");
    }
    if (!std::isfinite(absolute_separation)) {
      return violation("absolute_separation", absolute_separation, "absolute_separation is finite");
    }
  }
  return {};
}

int Clustering::singleton_count() const {
  return static_cast<int>(std::count(cluster_sizes.begin(), cluster_sizes.end(), 1));
}

Clustering clustering_of_labels(std::vector<int> label, int count) {
  Clustering c;
  c.cluster_count = count;
  c.cluster_sizes.assign(static_cast<std::size_t>(count), 0);
  for (const int l : label) ++c.cluster_sizes[static_cast<std::size_t>(l)];
  c.label = std::move(label);
  return c;
}

double embedding_rms_radius(const Eigen::MatrixXd& points) {
  if (points.rows() == 0) return 0.0;
  const Eigen::RowVectorXd centroid = points.colwise().mean();
  return std::sqrt((points.rowwise() - centroid).rowwise().squaredNorm().mean());
}

Clustering cluster_sweep_and_prune(const Eigen::MatrixXd& points, const SweepAndPruneOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("SweepAndPruneOptions: " + why);
  }
  if (points.cols() < 1) {
    throw std::invalid_argument("cluster_sweep_and_prune: expected at least 1 column, got 0");
  }
  if (!points.allFinite()) {
    throw std::invalid_argument("cluster_sweep_and_prune: every coordinate must be finite");
  }
  const int n = static_cast<int>(points.rows());
  const int dims = static_cast<int>(points.cols());

  Clustering result;
  result.embedding_scale = embedding_rms_radius(points);
  result.separation_used = options.mode == SeparationMode::relative
                               ? options.relative_separation * result.embedding_scale
                               : options.absolute_separation;
  const double sep = result.separation_used;

  DisjointSets<int> sets(n);
  if (options.mode == SeparationMode::relative && result.embedding_scale == 0) {
    // Zero scale: every point coincides, linked at any sep > 0.
    for (int i = 1; i < n; ++i) sets.unite(0, i);
  } else if (n > 1) {
    std::vector<std::vector<int>> orders(static_cast<std::size_t>(dims));
    int sweep = 0;
    std::int64_t fewest = -1;
    for (int d = 0; d < dims; ++d) {
      orders[d] = sorted_by(points, d);
      const std::int64_t count = overlapping_intervals(points, d, orders[d], sep);
      if (fewest < 0 || count < fewest) {
        fewest = count;
        sweep = d;
      }
    }
    result.sweep_dimension = sweep;
    // Coordinates copied row by row in sweep order, so the inner loop reads memory in
    // sequence: the candidate tests dominate the cost and are bound by memory traffic.
    const std::vector<int>& order = orders[sweep];
    const auto stride = static_cast<std::size_t>(dims);
    std::vector<double> sorted(static_cast<std::size_t>(n) * stride);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < dims; ++d) sorted[i * stride + d] = points(order[i], d);
    }
    for (int i = 0; i < n; ++i) {
      const double* a = &sorted[i * stride];
      for (int j = i + 1; j < n; ++j) {
        const double* b = &sorted[j * stride];
        if (!(b[sweep] - a[sweep] < sep)) break;
        ++result.candidate_pairs;
        bool overlap = true;
        for (int d = 0; d < dims && overlap; ++d) {
          overlap = d == sweep || std::abs(a[d] - b[d]) < sep;
        }
        if (overlap) {
          ++result.overlapping_pairs;
          sets.unite(order[i], order[j]);
        }
      }
    }
  }

  // Number the components in order of first appearance.
  result.label.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> label_of_root(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int root = sets.find(i);
    if (label_of_root[root] < 0) {
      label_of_root[root] = result.cluster_count++;
      result.cluster_sizes.push_back(0);
    }
    result.label[i] = label_of_root[root];
    ++result.cluster_sizes[label_of_root[root]];
  }
  return result;
}

}  // namespace mv
