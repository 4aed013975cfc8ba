#include "engine/manifold/internal/path_search.hpp"

#include <algorithm>
#include <limits>

namespace mv::internal {

void PathSearch::from_source(const NeighborhoodGraph& graph, Eigen::Index source) {
  std::fill(distance_.begin(), distance_.end(), std::numeric_limits<double>::infinity());
  offer(source, 0.0);
  settle(graph, 0, graph.vertex_count());
}

void PathSearch::settle(const NeighborhoodGraph& graph, Eigen::Index lo, Eigen::Index hi) {
  while (!heap_.empty()) {
    const auto [du, u] = heap_.top();
    heap_.pop();
    if (du > distance_[u]) continue;  // stale
    const size_t end = static_cast<size_t>(graph.row_offsets[u + 1]);
    for (size_t e = static_cast<size_t>(graph.row_offsets[u]); e < end; ++e) {
      const Eigen::Index v = graph.columns[e];
      if (v < lo || v >= hi) continue;
      offer(v, du + graph.weights[e]);
    }
  }
}

}  // namespace mv::internal
