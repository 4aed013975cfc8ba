#pragma once
// Incremental geodesics for appended points (new sessions at the end of an archive): the
// new neighbourhood graph has the old vertices first, in the same order, and the new ones
// after them. Rather than all-pairs shortest paths again:
//   - rows of new sources: Dijkstra from each (N_new × N, geodesics.hpp's geodesic_rows);
//   - rows of old sources: the old row, its new columns from the new rows (symmetry), then
//     only the improvements — Dijkstra seeded from the edges that touch a new vertex or
//     became shorter, propagating only where a distance drops by more than 2^-22 relative
//     (smaller drops are the float rounding of the stored row, not new paths);
//   - where an edge was removed or lengthened (a new point displaced an old neighbour, CTN
//     changed), the vertices whose every shortest path from the source used it (tight
//     within a relative 2^-22: stored distances are floats) are found in increasing distance
//     (Ramalingam & Reps) and restarted from their unaffected neighbours; the rest of the
//     row stays. A row that loses more than `rerun_fraction` of its vertices (a quarter by
//     default) runs one Dijkstra again instead, which is cheaper than repairing that much.
// Each old row is repaired in place in float with doubles only where it is touched
// (internal/row_repair.hpp, internal/old_row_update.hpp), so a source costs a read of its
// row plus what changed. Two drivers: rows from one store into another (geodesics on
// disk), and update_geodesics_in_place for geodesics in memory, which leaves the old
// matrix where it is and only adds the new rows (AppendedGeodesicStore): a fresh N × N
// would cost more to touch and fill than the update itself.
// Then the embedding comes from a block Lanczos run started from the previous one
// (warm_mds.hpp). The result equals a full recompute up to float rounding of the stored
// distances (tested against one).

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
  /// Of the recomputed sources, those that lost more than `rerun_fraction` of the old
  /// vertices, so that their row was run again from scratch instead of repaired.
  Eigen::Index rerun_sources = 0;
  /// New sources (Dijkstra each).
  Eigen::Index new_sources = 0;
  /// Old rows tried first, on copies, and how many of them would have run again; when more
  /// than `recompute_fraction` of them would, every row was computed afresh instead
  /// (`recomputed_all`: the result is then a full recompute's, in its waves).
  Eigen::Index sampled_sources = 0;
  Eigen::Index sampled_reruns = 0;
  bool recomputed_all = false;
  /// Old-to-old entries that changed.
  Eigen::Index shortened_entries = 0;
  /// Edges between old vertices removed or lengthened / added or shortened.
  Eigen::Index raised_edges = 0;
  Eigen::Index lowered_edges = 0;
  /// Entries of old rows whose shortest paths were lost (summed over sources).
  Eigen::Index lost_entries = 0;
  /// Wall seconds: the new rows' Dijkstras; the old rows' update; reading and writing the
  /// stores.
  double new_rows_s = 0;
  double old_rows_s = 0;
  double store_s = 0;
};

/// A row that loses more than this fraction of its old vertices' shortest paths is cheaper
/// to run again (one Dijkstra) than to repair: the repair visits each lost vertex twice
/// (finding it, then settling it) besides the tightness tests of its candidates. Generated
/// sessions, whose new segments displace many old neighbours, have many such rows
/// (perf/global_append.sh).
inline constexpr double kDefaultRerunFraction = 0.25;

/// When more than this fraction of the sampled old rows (every 64th, at least 16) would run
/// again, all rows are computed afresh: a row run again costs its lost search up to the
/// threshold and then a whole Dijkstra, where a full recompute's waves search about half of
/// each row (geodesics.hpp). Generated sessions, whose segments repeat the old ones, are
/// like that (perf/global_append.sh).
inline constexpr double kDefaultRecomputeFraction = 0.5;

/// `old_distances`: the geodesics of `old_graph` (N_old × N_old). `out`: receives the
/// geodesics of `new_graph` (N × N, N ≥ N_old), in blocks of options.source_block rows.
/// `rerun_fraction` ≥ 0: rows losing more than this fraction of N_old are run again
/// (infinity: every row is repaired; 0: every row that loses anything is run again).
/// `recompute_fraction` ≥ 0: see kDefaultRecomputeFraction (infinity: never).
IncrementalGeodesicResult incremental_geodesic_distances(const NeighborhoodGraph& old_graph,
                                                         const GeodesicStore& old_distances,
                                                         const NeighborhoodGraph& new_graph, GeodesicStore& out,
                                                         const GeodesicOptions& options = {},
                                                         double rerun_fraction = kDefaultRerunFraction,
                                                         double recompute_fraction = kDefaultRecomputeFraction);

/// The in-place form: `geodesics` holds the old graph's geodesics (an AppendedGeodesicStore
/// with nothing appended) and is left holding the new graph's, its old block updated where
/// it lies and the new vertices' rows appended (after a recompute, the whole matrix as its
/// block with nothing appended). The same bytes as the store form.
IncrementalGeodesicResult update_geodesics_in_place(const NeighborhoodGraph& old_graph,
                                                    const NeighborhoodGraph& new_graph,
                                                    AppendedGeodesicStore& geodesics,
                                                    const GeodesicOptions& options = {},
                                                    double rerun_fraction = kDefaultRerunFraction,
                                                    double recompute_fraction = kDefaultRecomputeFraction);

}  // namespace mv
