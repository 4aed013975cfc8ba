#pragma once
// The incremental update's step for one old source (incremental.hpp): what changed between
// the old and the new neighbourhood graph, found once, then each old row brought from the
// old graph's geodesics to the new graph's. Both drivers (rows through a store, and the old
// matrix updated in place) run the same step, so they give the same bytes.

#include <Eigen/Core>
#include <vector>

#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/internal/row_repair.hpp"
#include "engine/manifold/neighborhood_graph.hpp"

namespace mv::internal {

struct ChangedEdge {
  Eigen::Index a;
  Eigen::Index b;
  double weight;
};

/// Edges among the old vertices removed or lengthened (old weight) and added or shortened
/// (new weight), each undirected edge once (a < b); edges from an old vertex a to a new
/// one b (new weight).
struct GraphChanges {
  std::vector<ChangedEdge> raised;
  std::vector<ChangedEdge> lowered;
  std::vector<ChangedEdge> crossing;
};

/// The new graph has the old vertices first, in the same order.
GraphChanges graph_changes(const NeighborhoodGraph& old_graph, const NeighborhoodGraph& new_graph);

/// What one row's update did.
struct OldRowOutcome {
  /// Old vertices whose shortest paths from the source were lost (for a row run again, those
  /// found before the threshold stopped the search).
  Eigen::Index lost = 0;
  /// The row was run again from scratch (it lost more than the rerun threshold).
  bool rerun = false;
  /// Old entries that changed.
  Eigen::Index changed = 0;
};

/// Per-thread scratch of OldRowUpdate::update.
struct OldRowWorkspace {
  explicit OldRowWorkspace(Eigen::Index n) : repair(n), full_row(static_cast<size_t>(n)) {}
  RowRepair repair;
  std::vector<Eigen::Index> lost;
  std::vector<float> full_row;
};

class OldRowUpdate {
 public:
  /// `rerun_above`: a row that loses more than this many old vertices is run again.
  OldRowUpdate(const NeighborhoodGraph& old_graph, const NeighborhoodGraph& new_graph, const GraphChanges& changes,
               double rerun_above);

  /// `row`: source s's old geodesics (N_old entries), updated in place to the new graph's;
  /// `tail`: its distances to the new vertices (N − N_old entries `tail_stride` apart: column
  /// s of the new vertices' own rows).
  OldRowOutcome update(Eigen::Index s, float* row, const float* tail, Eigen::Index tail_stride,
                       OldRowWorkspace& work) const;

 private:
  const NeighborhoodGraph& old_graph_;
  const NeighborhoodGraph& new_graph_;
  const GraphChanges& changes_;
  double rerun_above_;
  SingleSourcePaths rerun_paths_;
};

}  // namespace mv::internal
