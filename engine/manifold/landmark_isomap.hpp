#pragma once
// Landmark Isomap (de Silva & Tenenbaum, "Global versus local methods in nonlinear
// dimensionality reduction", 2003): shortest paths from m landmarks only (m × N), classical
// MDS of the landmarks' m × m distances, and distance-based triangulation of every point
// from its squared distances to the landmarks.
//
// The landmark MDS is weighted: landmark l stands for the w_l of the N points whose nearest
// landmark (geodesically; first landmark on ties) it is, its Voronoi cell (Σ w = 1). With
// Δ the landmarks' squared distances, δ̄ = Δ w, J = I − 1 wᵀ and W = diag(w):
//   B_w = −½ · J Δ Jᵀ,   W^½ B_w W^½ = U Λ Uᵀ,   y_a = ½ · Λ^{−½} Uᵀ W^½ (δ̄ − δ_a)
// (δ_a: point a's squared distances to the landmarks). The exact method's B weights every
// point alike; the weights make the m landmarks a quadrature of it, so its top axes come out
// though max–min landmarks are spread evenly in geodesic distance rather than like the
// points. Without them (LandmarkWeights::uniform, w = 1/m: de Silva & Tenenbaum's formula)
// the landmarks over-represent the stretched regions, which WTN/CTN make far from flat: on
// perf/bench_hours's st data (N = 8000, m = 500) 4.4 % of the extent from the exact
// embedding (Procrustes), weighted 0.005 %. For a landmark the formula gives back its own
// coordinates, so with m = N (every cell one point, w = 1/N) the result is classical MDS of
// all points (tested). The graph is the same one the exact method uses (WTN and CTN already
// in it), so the temporal adjustments apply before the shortest paths exactly as there.
//
// Landmarks are chosen by max–min distance: the first from the seed, each next one the point
// farthest (geodesically) from all landmarks so far, first index on ties. Deterministic.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/manifold/mds.hpp"
#include "engine/manifold/neighborhood_graph.hpp"

namespace mv {

/// The landmarks' weights in the landmark MDS: their Voronoi cells' shares of the N points
/// (the default), or 1/m each (de Silva & Tenenbaum's unweighted landmark MDS).
enum class LandmarkWeights { voronoi, uniform };

struct LandmarkOptions {
  /// Landmarks m; ≥ dims + 2 (capped at N).
  int landmarks = 500;
  /// Picks the first landmark.
  std::uint64_t seed = 1;
  LandmarkWeights weights = LandmarkWeights::voronoi;

  std::string Validate() const;
};

struct LandmarkResult {
  /// N×d embedding, column signs fixed as classical_mds's.
  Eigen::MatrixXd embedding;
  /// N × the top-d eigenvalues of W^½ B_w W^½ (unclipped): estimates of the exact method's
  /// eigenvalues, equal to them with m = N.
  Eigen::VectorXd eigenvalues;
  /// Landmark vertices in the order chosen.
  std::vector<Eigen::Index> landmarks;
  /// The landmarks' weights w (same order; Σ w = 1).
  Eigen::VectorXd weights;
  /// m × N geodesic distances from the landmarks (double).
  Eigen::MatrixXd landmark_distances;
  MdsSummary summary;
};

/// Landmark ST-Isomap's steps 2–3 on a connected graph. Throws std::invalid_argument on bad
/// options, fewer than dims + 2 landmarks, or a disconnected graph.
LandmarkResult landmark_isomap(const NeighborhoodGraph& graph, const LandmarkOptions& options, const MdsOptions& mds);

/// Max–min landmark choice alone (the first `m` rows of the distances are returned too).
std::vector<Eigen::Index> maxmin_landmarks(const NeighborhoodGraph& graph, Eigen::Index m, std::uint64_t seed,
                                           Eigen::MatrixXd* distances = nullptr);

}  // namespace mv
