#pragma once
// One row of geodesics being repaired in place (incremental.cpp): the float row holds the
// old distances, and only the vertices the repair touches get a double value, kept beside
// it and written back at the end. An untouched vertex reads as its float promoted to double,
// exactly what a full copy of the row into doubles would give, so the repair costs what it
// touches, not N per source. Marks are stamped per row, so nothing is cleared between rows.

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/manifold/neighborhood_graph.hpp"

namespace mv::internal {

class RowRepair {
 public:
  explicit RowRepair(Eigen::Index n);

  /// Starts a row: `row` (N floats) is read and, at finish(), written.
  void begin(float* row);
  double value(Eigen::Index v) const {
    return touched_[static_cast<size_t>(v)] == stamp_ ? exact_[static_cast<size_t>(v)] : static_cast<double>(row_[v]);
  }
  void set(Eigen::Index v, double x);
  bool affected(Eigen::Index v) const { return affected_[static_cast<size_t>(v)] == stamp_; }
  void mark_affected(Eigen::Index v) { affected_[static_cast<size_t>(v)] = stamp_; }

  /// Takes `x` for v when it is below v's value by more than the relative `margin`, and
  /// queues v for settle().
  void offer(Eigen::Index v, double x, double margin) {
    if (x < value(v) * (1.0 - margin)) {
      set(v, x);
      heap_push(x, v);
    }
  }
  /// Dijkstra from the queued vertices over the edges into [lo, hi), with offer()'s margin.
  void settle(const NeighborhoodGraph& graph, Eigen::Index lo, Eigen::Index hi, double margin);
  /// Writes the touched values back as floats; returns how many of them below `count_below`
  /// changed.
  Eigen::Index finish(Eigen::Index count_below);

  /// A min-queue of (distance, vertex) for the caller's own ordered scans (its storage is
  /// kept between rows).
  std::vector<std::pair<double, std::uint32_t>>& scratch_queue() { return scratch_; }

 private:
  void heap_push(double x, Eigen::Index v);

  float* row_ = nullptr;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint32_t> affected_;
  std::vector<double> exact_;
  std::vector<std::uint32_t> touched_list_;
  std::vector<std::pair<double, std::uint32_t>> heap_;
  std::vector<std::pair<double, std::uint32_t>> scratch_;
};

}  // namespace mv::internal
