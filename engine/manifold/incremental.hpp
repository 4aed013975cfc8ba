#pragma once
// Incremental geodesics for appended points (new sessions at the end of an archive): the
// new neighbourhood graph has the old vertices first, in the same order, and the new ones
// after them. Rather than all-pairs shortest paths again:
//   - rows of new sources: Dijkstra from each (N_new × N);
//   - rows of old sources: the old row, its new columns from the new rows (symmetry), then
//     only the improvements — Dijkstra seeded from the edges that touch a new vertex or
//     became shorter, propagating only where a distance drops;
//   - where an edge was removed or lengthened (a new point displaced an old neighbour, CTN
//     changed), the vertices whose every shortest path from the source used it (tight
//     within a relative 1e-6: stored distances are floats) are found in increasing distance
//     (Ramalingam & Reps) and restarted from their unaffected neighbours; the rest of the
//     row stays.
// Then the embedding comes from Lanczos started from the previous solution
// (streamed_mds.hpp: warm_start_vector). The result equals a full recompute up to float
// rounding of the stored distances (tested against one).

#include <Eigen/Core>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/neighborhood_graph.hpp"

namespace mv {

struct IncrementalGeodesicResult {
  GeodesicStatus status = GeodesicStatus::not_run;
  std::string message = "was not called";
  /// Old sources with vertices whose shortest paths were lost (a removed or lengthened edge
  /// was on them), and old sources whose rows only needed improvements.
  Eigen::Index recomputed_sources = 0;
  Eigen::Index updated_sources = 0;
  /// New sources (Dijkstra each).
  Eigen::Index new_sources = 0;
  /// Old-to-old entries that changed.
  Eigen::Index shortened_entries = 0;
  /// Edges between old vertices removed or lengthened / added or shortened.
  Eigen::Index raised_edges = 0;
  Eigen::Index lowered_edges = 0;
};

/// `old_distances`: the geodesics of `old_graph` (N_old × N_old). `out`: receives the
/// geodesics of `new_graph` (N × N, N ≥ N_old), in blocks of options.source_block rows.
IncrementalGeodesicResult incremental_geodesic_distances(const NeighborhoodGraph& old_graph,
                                                         const GeodesicStore& old_distances,
                                                         const NeighborhoodGraph& new_graph, GeodesicStore& out,
                                                         const GeodesicOptions& options = {});

}  // namespace mv
