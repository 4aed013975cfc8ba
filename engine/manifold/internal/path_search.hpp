#pragma once
// Textbook Dijkstra (binary heap of (distance, vertex), lazy deletion, paths summed in
// double) for the block-wise, landmark and incremental geodesics. It reaches the least
// fixed point of d(v) = min(seed(v), min_u fl(d(u) + w(u, v))), which does not depend on
// the heap or the order of equal keys, so it gives the same doubles as geodesics.cpp's
// kernel on the same seeds (that file's comment says why its packed heap does too).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "engine/manifold/neighborhood_graph.hpp"

namespace mv::internal {

class PathSearch {
 public:
  explicit PathSearch(Eigen::Index n) : distance_(static_cast<size_t>(n)) {}

  /// Tentative distances, read and written by the caller between the calls below.
  std::vector<double>& distance() { return distance_; }

  /// Every vertex set to +∞, `source` to 0, and settled.
  void from_source(const NeighborhoodGraph& graph, Eigen::Index source);
  /// Offers `value` for vertex v (kept when smaller); settle() propagates it.
  void offer(Eigen::Index v, double value) {
    if (value < distance_[static_cast<size_t>(v)]) {
      distance_[static_cast<size_t>(v)] = value;
      heap_.emplace(value, static_cast<std::uint32_t>(v));
    }
  }
  /// Propagates every offered value over the edges into vertices [lo, hi) (the others are
  /// final and are not relaxed into).
  void settle(const NeighborhoodGraph& graph, Eigen::Index lo, Eigen::Index hi);

 private:
  using Entry = std::pair<double, std::uint32_t>;
  std::vector<double> distance_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
};

}  // namespace mv::internal
