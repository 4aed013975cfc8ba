#pragma once
// Steps 3 and after of ST-Isomap once the geodesics are in a GeodesicStore: the eigensolve
// (cold Lanczos, or from a previous embedding by warm block Lanczos, warm_mds.hpp), the
// residual variance, the status. Shared by the blockwise method and the update from an
// earlier run (st_isomap_update.hpp).

#include <Eigen/Core>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/st_isomap.hpp"

namespace mv::internal {

/// Fills `result`'s embedding, eigenvalues, residual variance (when asked), eigensolver
/// summary, status and the eigensolve / residual-variance times.
/// `previous_embedding`: N_old × d of the earlier run (its points first), or nullptr for a cold solve.
void finish_from_store(const GeodesicStore& store, const StIsomapOptions& options, StIsomapResult& result,
                       const Eigen::MatrixXd* previous_embedding = nullptr);

}  // namespace mv::internal
