#pragma once
// Classical MDS of an updated distance matrix from the previous embedding (the incremental
// update, incremental.hpp). A Lanczos run warm-started from one vector saves nothing; the
// previous d eigenvectors instead span nearly the new top-d space, so a block Lanczos
// (block Krylov) run from a block of them (plus a few extra columns) with Rayleigh–Ritz over
// the whole basis converges in a few passes, and one pass over S serves the whole block
// (internal/block_product.hpp). Against subspace iteration from the same block (the first
// version): 6 passes instead of 8 on the N = 8 000 append of perf/bench_hours, whose
// residuals fall ~50× per pass. Stopping is Spectra's test on the true residual,
// ‖B·v − λ·v‖ ≤ tolerance·|λ| for each of the d pairs (the tolerance bounded below by
// WarmMdsOptions::tolerance_floor); when it is not met within max_passes the cold Lanczos
// solve (classical_mds) runs instead.

#include <Eigen/Core>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/mds.hpp"

namespace mv {

struct WarmMdsOptions {
  /// Columns beyond d in the block (deterministic pseudo-random starts); d + extra ≤ 8.
  int extra_columns = 2;
  /// Passes over S (block products) before falling back to the cold solve; ≥ 1.
  int max_passes = 30;
  /// The residual test uses max(MdsOptions::tolerance, this). An update's geodesics differ
  /// from a recompute's by float rounding and the repair's 1e-6 slack, which moves the
  /// embedding by ~1.6e-8 relative (perf/bench_hours, N = 8 000, at either tolerance), so
  /// iterating below 1e-8 refines nothing the input holds (and costs a pass there). 0: the
  /// MdsOptions tolerance alone.
  double tolerance_floor = 1e-8;
};

struct WarmMdsResult {
  MdsResult mds;
  /// Block products done by the iteration (each one pass over S).
  Eigen::Index passes = 0;
  /// The cold Lanczos solve ran because the iteration did not converge.
  bool fell_back = false;
};

/// `previous_embedding`: N_old × d (N_old ≤ N), the old points first in the same order; its
/// columns start the block, extended by zeros to the new points (the first product fills
/// them in). Same output conventions as classical_mds (signs, √λ₊ scaling).
WarmMdsResult warm_classical_mds(const Eigen::Ref<const GeodesicMatrix>& distances, const MdsOptions& options,
                                 const Eigen::Ref<const Eigen::MatrixXd>& previous_embedding,
                                 const WarmMdsOptions& warm = {});

/// The same for S in an append's in-memory layout (incremental.hpp's update_geodesics_in_place);
/// the fallback is the streamed cold solve over the store.
WarmMdsResult warm_classical_mds(const AppendedGeodesicStore& distances, const MdsOptions& options,
                                 const Eigen::Ref<const Eigen::MatrixXd>& previous_embedding,
                                 const WarmMdsOptions& warm = {});

/// The same for S in a store (streamed_mds.hpp's setting): whole rows read about 64 MiB at
/// a time per pass; the fallback is streamed_classical_mds.
WarmMdsResult warm_streamed_classical_mds(const GeodesicStore& store, const MdsOptions& options,
                                          const Eigen::Ref<const Eigen::MatrixXd>& previous_embedding,
                                          const WarmMdsOptions& warm = {});

}  // namespace mv
