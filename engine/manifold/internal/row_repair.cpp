#include "engine/manifold/internal/row_repair.hpp"

#include <algorithm>
#include <functional>

namespace mv::internal {

RowRepair::RowRepair(Eigen::Index n)
    : touched_(static_cast<size_t>(n), 0), affected_(static_cast<size_t>(n), 0), exact_(static_cast<size_t>(n), 0.0) {}

void RowRepair::begin(float* row, Eigen::Index stored, const float* tail, Eigen::Index tail_stride) {
  row_ = row;
  stored_ = stored;
  touched_list_.clear();
  heap_.clear();
  if (++stamp_ == 0) {  // wrapped: old stamps could match again
    std::fill(touched_.begin(), touched_.end(), 0);
    std::fill(affected_.begin(), affected_.end(), 0);
    stamp_ = 1;
  }
  // The tail is held as touched values, so value() never reads past the stored entries.
  const Eigen::Index n = static_cast<Eigen::Index>(touched_.size());
  for (Eigen::Index v = stored; v < n; ++v) set(v, static_cast<double>(tail[(v - stored) * tail_stride]));
}

void RowRepair::set(Eigen::Index v, double x) {
  const size_t i = static_cast<size_t>(v);
  if (touched_[i] != stamp_) {
    touched_[i] = stamp_;
    touched_list_.push_back(static_cast<std::uint32_t>(v));
  }
  exact_[i] = x;
}

void RowRepair::heap_push(double x, Eigen::Index v) {
  heap_.emplace_back(x, static_cast<std::uint32_t>(v));
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

void RowRepair::settle(const NeighborhoodGraph& graph, Eigen::Index lo, Eigen::Index hi, double margin) {
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [du, u] = heap_.back();
    heap_.pop_back();
    if (du > value(u)) continue;  // stale
    const size_t end = static_cast<size_t>(graph.row_offsets[u + 1]);
    for (size_t e = static_cast<size_t>(graph.row_offsets[u]); e < end; ++e) {
      const Eigen::Index v = graph.columns[e];
      if (v < lo || v >= hi) continue;
      offer(v, du + graph.weights[e], margin);
    }
  }
}

Eigen::Index RowRepair::finish() {
  Eigen::Index changed = 0;
  for (const std::uint32_t v : touched_list_) {
    if (static_cast<Eigen::Index>(v) >= stored_) continue;
    const float f = static_cast<float>(exact_[v]);
    changed += f != row_[v];
    row_[v] = f;
  }
  return changed;
}

}  // namespace mv::internal
