#include "engine/manifold/temporal_neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "engine/manifold/internal/format.hpp"

#include "engine/numeric/disjoint_sets.hpp"

namespace mv {

namespace {

using internal::format_number;

}  // namespace

std::string TemporalNeighborOptions::Validate() const {
  if (!std::isfinite(c_atn) || c_atn == 0.0) {
    return "c_atn = " + format_number(c_atn) +
           "; violated: c_atn != 0 and finite (negative keeps "
           "the spatial distance)";
  }
  if (!(c_ctn >= 1.0) || !std::isfinite(c_ctn)) {
    return "c_ctn = " + format_number(c_ctn) + "; violated: 1 <= c_ctn < inf";
  }
  return "";
}

std::vector<DirectedEdge> weighted_temporal_edges(const Eigen::Ref<const PointMatrix>& points,
                                                  const SequenceLayout& layout,
                                                  const TemporalNeighborOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("TemporalNeighborOptions: " + why);
  }
  if (layout.point_count() != points.rows()) {
    throw std::invalid_argument("weighted_temporal_edges: layout has " + std::to_string(layout.point_count()) +
                                " points, expected " + std::to_string(points.rows()));
  }
  std::vector<DirectedEdge> edges;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!layout.has_successor(i)) continue;
    const double d = point_distance(points, i, i + 1);
    edges.push_back({i, i + 1, options.c_atn < 0 ? d : d / options.c_atn});
  }
  return edges;
}

std::vector<std::pair<Eigen::Index, Eigen::Index>> common_temporal_neighbors(const Neighborhoods& neighborhoods,
                                                                             const SequenceLayout& layout) {
  const Eigen::Index n = neighborhoods.point_count();
  if (layout.point_count() != n) {
    throw std::invalid_argument("common_temporal_neighbors: layout has " + std::to_string(layout.point_count()) +
                                " points, expected " + std::to_string(n));
  }
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  std::vector<Eigen::Index> next;  // nbhd(x+1), sorted by index for lookups
  for (Eigen::Index x = 0; x < n; ++x) {
    if (!layout.has_successor(x)) continue;
    const auto of_next = neighborhoods.neighbors_of(x + 1);
    next.assign(of_next.begin(), of_next.end());
    std::sort(next.begin(), next.end());
    std::vector<Eigen::Index> found;
    for (const Eigen::Index y : neighborhoods.neighbors_of(x)) {
      if (layout.has_successor(y) && std::binary_search(next.begin(), next.end(), y + 1)) {
        found.push_back(y);
      }
    }
    std::sort(found.begin(), found.end());
    for (const Eigen::Index y : found) pairs.emplace_back(x, y);
  }
  return pairs;
}

std::vector<DirectedEdge> common_temporal_edges(const Neighborhoods& neighborhoods,
                                                const std::vector<std::pair<Eigen::Index, Eigen::Index>>& pairs,
                                                const TemporalNeighborOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("TemporalNeighborOptions: " + why);
  }
  std::vector<DirectedEdge> edges;
  edges.reserve(pairs.size());
  for (const auto& [x, y] : pairs) {
    const auto nbrs = neighborhoods.neighbors_of(x);
    const auto dists = neighborhoods.distances_of(x);
    const auto at = std::find(nbrs.begin(), nbrs.end(), y);
    if (at == nbrs.end()) {
      throw std::invalid_argument("common_temporal_edges: " + std::to_string(y) + " is not a neighbour of " +
                                  std::to_string(x));
    }
    edges.push_back({x, y, dists[static_cast<size_t>(at - nbrs.begin())] / options.c_ctn});
  }
  return edges;
}

Eigen::Index Components::non_singleton_count() const {
  return static_cast<Eigen::Index>(std::count_if(sizes.begin(), sizes.end(), [](Eigen::Index s) { return s > 1; }));
}

Components link_components(Eigen::Index n, const std::vector<std::pair<Eigen::Index, Eigen::Index>>& pairs) {
  DisjointSets<Eigen::Index> sets(n);
  for (const auto& [a, b] : pairs) {
    if (a < 0 || a >= n || b < 0 || b >= n) {
      throw std::invalid_argument("link_components: pair (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") outside [0, " + std::to_string(n) + ")");
    }
    sets.unite(a, b);
  }
  Components result;
  result.component_of.assign(static_cast<size_t>(n), -1);
  std::vector<Eigen::Index> label_of_root(static_cast<size_t>(n), -1);
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Index root = sets.find(v);
    Eigen::Index& label = label_of_root[static_cast<size_t>(root)];
    if (label < 0) {
      label = result.count();
      result.sizes.push_back(0);
    }
    result.component_of[static_cast<size_t>(v)] = label;
    ++result.sizes[static_cast<size_t>(label)];
  }
  return result;
}

}  // namespace mv
