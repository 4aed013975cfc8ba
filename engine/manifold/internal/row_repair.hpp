#pragma once
// One row of geodesics being repaired in place (incremental.cpp): the float row holds the
// old distances, and only the vertices the repair touches get a double value, kept beside
// it and written back at the end. An untouched vertex reads as its float promoted to double,
// exactly what a full copy of the row into doubles would give, so the repair costs what it
// touches, not N per source. Marks are stamped per row, so nothing is cleared between rows.
// The row may be split: its first entries stored (written back), the rest a read-only tail
// (the source's distances to appended vertices, which the repair never lowers), so an old
// row can be repaired where it lies in the old matrix, without a copy to the new width.

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/manifold/neighborhood_graph.hpp"

namespace mv::internal {

class RowRepair {
 public:
  explicit RowRepair(Eigen::Index n);

  /// Starts a row of N entries: [0, stored) are `row`, read and, at finish(), written;
  /// [stored, N) are tail[0], tail[tail_stride], …, read only (a column of the new rows).
  void begin(float* row, Eigen::Index stored, const float* tail, Eigen::Index tail_stride);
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
  /// Writes the touched stored values back as floats; returns how many of them changed.
  Eigen::Index finish();

  /// A min-queue of (distance, vertex) for the caller's own ordered scans (its storage is
  /// kept between rows).
  std::vector<std::pair<double, std::uint32_t>>& scratch_queue() { return scratch_; }

 private:
  void heap_push(double x, Eigen::Index v);

  float* row_ = nullptr;
  Eigen::Index stored_ = 0;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint32_t> affected_;
  std::vector<double> exact_;
  std::vector<std::uint32_t> touched_list_;
  std::vector<std::pair<double, std::uint32_t>> heap_;
  std::vector<std::pair<double, std::uint32_t>> scratch_;
};

}  // namespace mv::internal
