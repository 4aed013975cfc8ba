#pragma once
// Spatio-temporal Isomap (Jenkins & Matarić §3), the facade of engine/manifold: points in
// temporal order (rows) with optional sequence breaks in, an embedding and a summary out.
//
//   spatial: Isomap — neighbourhoods → shortest paths → classical MDS;
//   st:      the same with Weighted Temporal Neighbors and Common Temporal Neighbors
//            (temporal_neighbors.hpp) in the neighbourhood graph;
//   pca:     the linear baseline.
//
// Deterministic: the same input and options give identical bytes for any thread count.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/landmark_isomap.hpp"
#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/mds.hpp"
#include "engine/manifold/neighbors.hpp"
#include "engine/manifold/temporal_neighbors.hpp"

namespace mv {

enum class EmbeddingMode { spatial, st, pca };

/// How geodesics and the eigensolve run at scale (hours-scale archives):
///   exact:     N×N in memory (geodesics.hpp, mds.hpp);
///   blockwise: rows in blocks into a GeodesicStore, MDS streamed over them (same result);
///   landmark:  de Silva & Tenenbaum's landmark MDS (m × N; an approximation);
///   automatic: exact up to exact_max_points, blockwise up to blockwise_max_points, else landmark.
enum class GeodesicMethod { automatic, exact, blockwise, landmark };
std::string_view to_string(GeodesicMethod method);
std::optional<GeodesicMethod> geodesic_method_from_string(std::string_view text);
std::string_view to_string(EmbeddingMode mode);
std::optional<EmbeddingMode> embedding_mode_from_string(std::string_view text);

struct StIsomapOptions {
  /// spatial (plain Isomap), st (WTN + CTN, the paper's method) or pca (baseline).
  EmbeddingMode mode = EmbeddingMode::st;
  /// k-nearest neighbours or an epsilon-ball.
  NeighborhoodType neighborhood = NeighborhoodType::k_nearest;
  /// Neighbours per point (k_nearest); ≥ 1. Method notes: 8 for primitives, 4 for behaviors.
  int k = 8;
  /// Radius (epsilon_ball), input units; > 0.
  double epsilon = 0.0;
  /// euclidean, or phase_space (positions concatenated with velocities, paper §3).
  DistanceMetric metric = DistanceMetric::euclidean;
  /// Weight of the velocities in phase space; > 0 (1 = velocity per index step as is).
  double velocity_weight = 1.0;
  /// Embedding dimensions d; ≥ 1.
  int dims = 2;
  /// CTN distance divisor (st); ≥ 1. Paper: "significantly large"; default 100.
  double c_ctn = 100.0;
  /// WTN distance divisor (st); ≠ 0; negative keeps the spatial distance (the paper's flag).
  double c_atn = 1.0;
  /// Nontrivial neighbours: same-sequence points within this many indices are not spatial
  /// neighbours; ≥ 0. 0 for segments; for frames of a stream, a few frames' worth.
  int trivial_window = 0;
  /// When the graph is disconnected, join every pair of components by its shortest link
  /// (as scikit-learn does) instead of stopping with status disconnected_graph.
  bool join_components = false;
  /// Lanczos settings (MdsOptions): basis size (0 = automatic), restarts, tolerance.
  int lanczos_vectors = 0;
  int max_restarts = 1000;
  double eigen_tolerance = 1e-10;
  /// Compute the residual variance per dimension (an O(N²·d) pass; O(N²·D) for pca).
  bool residual_variance = true;

  /// Method of steps 2-3 (GeodesicMethod). Not part of a session's derive config (a
  /// session is small); the global vocabulary sets these from its `global:` section.
  GeodesicMethod geodesic_method = GeodesicMethod::exact;
  Eigen::Index exact_max_points = 20000;
  Eigen::Index blockwise_max_points = 60000;
  /// Sources per block (blockwise) and per wave (exact); equal values give equal results.
  int geodesic_block = 64;
  LandmarkOptions landmark;
  /// Where blockwise puts the N×N rows (e.g. a chunked HDF5 file); empty = in memory.
  GeodesicStoreFactory geodesic_store;

  /// "" when valid, otherwise "field = value; violated: condition".
  std::string Validate() const;

  /// The method used for N points (resolves automatic).
  GeodesicMethod method_for(Eigen::Index points) const;

  NeighborhoodOptions neighborhood_options() const;
  TemporalNeighborOptions temporal_options() const;
  MdsOptions mds_options() const;
};

enum class StIsomapStatus {
  not_run,
  ok,
  /// The neighbourhood graph is disconnected and join_components is off.
  disconnected_graph,
  /// The eigensolver did not converge (the embedding is its best estimate).
  eigensolver_failed,
};
std::string_view to_string(StIsomapStatus status);

/// Wall time per phase, seconds; −1 = phase not run.
struct StIsomapTimes {
  double neighbors_s = -1;
  double temporal_neighbors_s = -1;
  double graph_s = -1;
  double geodesics_s = -1;
  double eigensolve_s = -1;
  double residual_variance_s = -1;
  double total_s = -1;
};

struct StIsomapSummary {
  StIsomapStatus status = StIsomapStatus::not_run;
  std::string message = "was not called";
  EmbeddingMode mode = EmbeddingMode::st;
  Eigen::Index points = -1;
  Eigen::Index input_dims = -1;
  Eigen::Index sequences = -1;
  /// Directed spatial neighbour entries (N·k for k_nearest).
  Eigen::Index spatial_neighbors = -1;
  /// WTN edges i ↔ i+1 (st).
  Eigen::Index wtn_edges = -1;
  /// Directed CTN pairs (st).
  Eigen::Index ctn_pairs = -1;
  /// CTN connected components with more than one point (st).
  Eigen::Index ctn_components = -1;
  /// Undirected edges of the symmetric neighbourhood graph (after any joining links).
  Eigen::Index graph_edges = -1;
  /// Connected components of the graph before joining.
  Eigen::Index graph_components = -1;
  /// Links added by join_components.
  Eigen::Index joining_links = -1;
  MdsSummary eigensolver;
  /// Method of steps 2-3 actually used (spatial and st).
  GeodesicMethod geodesic_method = GeodesicMethod::exact;
  /// Landmarks used (landmark method); −1 otherwise.
  Eigen::Index landmarks = -1;
  /// Points whose geodesics and embedding came from an earlier run (st_isomap_update);
  /// 0 = computed from scratch.
  Eigen::Index prior_points = 0;
  /// Of an update: every geodesic row was computed afresh, because most of a sample of
  /// the old rows would have been run again (incremental.hpp's kDefaultRecomputeFraction).
  bool prior_geodesics_recomputed = false;
  StIsomapTimes times;

  /// One line: status, counts and total time.
  std::string BriefReport() const;
};

struct StIsomapResult {
  /// N×d embedding (empty unless status is ok or eigensolver_failed).
  Eigen::MatrixXd embedding;
  /// Top-d eigenvalues (of B for Isomap, covariance for PCA).
  Eigen::VectorXd eigenvalues;
  /// Residual variance using the first 1..d dimensions (empty when not computed).
  Eigen::VectorXd residual_variance;
  /// Directed CTN pairs (x, y) (st).
  std::vector<std::pair<Eigen::Index, Eigen::Index>> ctn_pairs;
  /// CTN connected components of every point (st; singletons included).
  Components ctn_components;
  /// Connected components of the neighbourhood graph, before any joining.
  Components graph_components;
  /// Landmark vertices (landmark method).
  std::vector<Eigen::Index> landmarks;
  StIsomapSummary summary;
};

/// The neighbourhood graph of step 1 as st_isomap builds it (phase space, neighbourhoods,
/// WTN and CTN for st, joining links); `result` receives the step-1 parts of the result
/// and summary. For callers that keep the graph (incremental updates, benchmarks).
NeighborhoodGraph st_isomap_graph(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                  const StIsomapOptions& options, StIsomapResult& result);

/// Runs the chosen mode. `points` is taken by value so a caller can move a large matrix in
/// and have it released as soon as the neighbourhoods are known. `sequence_starts`: indices
/// where a new sequence starts (see SequenceLayout). Throws std::invalid_argument on invalid
/// options or input (sizes, non-finite values, too few points); a disconnected graph or a
/// failed eigensolve is a status in the summary.
StIsomapResult st_isomap(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                         const StIsomapOptions& options);

}  // namespace mv
