#pragma once
// Landmark Isomap (de Silva & Tenenbaum, "Global versus local methods in nonlinear
// dimensionality reduction", 2003): shortest paths from m landmarks only (m × N), classical
// MDS of the landmarks' m × m distances, and distance-based triangulation of every point
// from its squared distances to the landmarks:
//   y_a = ½ · Λ^{−½} Vᵀ (δ̄ − δ_a),   δ̄ = mean of the landmarks' squared-distance columns.
// For a landmark this gives back its own MDS coordinates, so with m = N the result is
// classical MDS of all points (tested). The graph is the same one the exact method uses
// (WTN and CTN already in it), so the temporal adjustments apply before the shortest paths
// exactly as there.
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

struct LandmarkOptions {
  /// Landmarks m; ≥ dims + 2 (capped at N).
  int landmarks = 500;
  /// Picks the first landmark.
  std::uint64_t seed = 1;

  std::string Validate() const;
};

struct LandmarkResult {
  /// N×d embedding, column signs fixed as classical_mds's.
  Eigen::MatrixXd embedding;
  /// Top-d eigenvalues of the landmarks' double-centred squared distances (unclipped).
  Eigen::VectorXd eigenvalues;
  /// Landmark vertices in the order chosen.
  std::vector<Eigen::Index> landmarks;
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
