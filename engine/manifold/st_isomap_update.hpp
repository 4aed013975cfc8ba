#pragma once
// ST-Isomap that keeps its geodesics for a later run, and the later run itself: when
// sequences are appended to the input (new sessions at the end of an archive), the
// geodesics are updated from the earlier ones (incremental.hpp) instead of recomputed,
// and the eigensolve starts from the earlier embedding (warm_mds.hpp). Both leave the geodesics of
// their input in the caller's store, so updates can follow one another.
//
// The result is st_isomap's (same graph, same eigenproblem) up to the float rounding of
// the stored geodesics and the eigensolver's tolerance: not bit-identical to a run from
// scratch, which stays available and is what the update is tested against.

#include <Eigen/Core>
#include <vector>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/st_isomap.hpp"

namespace mv {

/// What an earlier run over the first `distances->points()` rows of the input left.
struct StIsomapPrior {
  /// Its geodesics (N_old × N_old).
  const GeodesicStore* distances = nullptr;
  /// Its embedding (N_old × dims).
  Eigen::MatrixXd embedding;
  /// Its neighbourhood graph (`graph_out` of that run); nullptr = rebuilt from the first
  /// N_old rows, which costs a second kNN search over the whole input.
  const NeighborhoodGraph* graph = nullptr;
};

/// st_isomap (modes spatial and st) with the geodesics computed into `geodesics` (N × N)
/// and left there; the eigensolve streams over that store. `graph_out`: receives the
/// neighbourhood graph, for a later update's prior (optional).
StIsomapResult st_isomap_keeping(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                 const StIsomapOptions& options, GeodesicStore& geodesics,
                                 NeighborhoodGraph* graph_out = nullptr);

/// As st_isomap_keeping, for an input whose first N_old rows (and the sequence starts
/// before N_old) are the prior run's input. The summary's `prior_points` says how many
/// points were carried over. Throws std::invalid_argument when the prior does not fit
/// (sizes, dimensions, a sequence that straddles N_old, a graph of another size).
StIsomapResult st_isomap_update(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                const StIsomapOptions& options, const StIsomapPrior& prior, GeodesicStore& geodesics,
                                NeighborhoodGraph* graph_out = nullptr);

/// The same in place, for geodesics held in memory: `geodesics` holds the prior's geodesics
/// (nothing appended; prior.distances is null or this store) and is left holding this
/// input's, the old block updated where it lies and the new rows appended
/// (update_geodesics_in_place), so the update allocates and copies no N × N matrix.
StIsomapResult st_isomap_update(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                const StIsomapOptions& options, const StIsomapPrior& prior,
                                AppendedGeodesicStore& geodesics, NeighborhoodGraph* graph_out = nullptr);

}  // namespace mv
