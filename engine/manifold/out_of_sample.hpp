#pragma once
// Out-of-sample extension of an Isomap embedding: new points placed in an existing embedding
// without recomputing it (Bengio et al. 2004, "Out-of-sample extensions for LLE, Isomap,
// MDS, Eigenmaps, and spectral clustering"; for classical MDS the formula is Gower's, 1968).
//
// A new point x joins the neighbourhood graph by edges to its k nearest embedded points; its
// geodesic distance to embedded point j is δ(j) = min over those neighbours n of
// w(x, n) + D(n, j), and its coordinates are
//     y = ½ (YᵀY)⁻¹ Yᵀ (μ − δ²),   μ_j = mean_i D(i, j)²,
// which gives back row j of Y when x coincides with embedded point j (Y is centred and
// YᵀY = Λ for classical MDS; the least-squares form also holds when Y is only close to it).
//
// Spatio-temporal: new points come as a sequence (the segments of a new take, in order), and
// the edge (x_t, n) gets the Common Temporal Neighbour reduction of the graph, divided by
// c_ctn, when n + 1 (same embedded sequence) is also a neighbour of x_{t+1}. So a new
// performance of a primitive lands on the group its exemplars collapsed into.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/neighborhood_graph.hpp"
#include "engine/manifold/sequences.hpp"

namespace mv {

struct ExtensionOptions {
  /// Embedded neighbours of a new point; ≥ 1 (the graph's k is the natural choice).
  int k = 8;
  /// CTN divisor for the edges of a new sequence; ≥ 1 (1 = no reduction).
  double c_ctn = 100.0;

  std::string Validate() const;
};

/// Where a new point landed.
struct PlacedPoint {
  /// 1×d coordinates in the embedding's frame.
  Eigen::RowVectorXd coordinates;
  /// The nearest embedded point in input space and its Euclidean distance.
  Eigen::Index nearest = -1;
  double nearest_distance = 0.0;
  /// Edges to embedded points that were reduced as Common Temporal Neighbours.
  int ctn_edges = 0;
};

class EmbeddingExtension {
 public:
  /// `points` (N × D, in temporal order with `layout`), the neighbourhood `graph` the
  /// embedding was computed from and the N × d `embedding`. Runs one Dijkstra per embedded
  /// point for μ (no N × N matrix). Throws std::invalid_argument on inconsistent sizes, a
  /// disconnected graph or a degenerate embedding.
  EmbeddingExtension(PointMatrix points, SequenceLayout layout, NeighborhoodGraph graph, Eigen::MatrixXd embedding);

  /// Places `sequence` (M × D rows in temporal order, one sequence), each row independently
  /// but with the CTN test against its successor. In parallel; the result does not depend
  /// on the thread count. Throws std::invalid_argument on bad options or dimensions.
  std::vector<PlacedPoint> place(const PointMatrix& sequence, const ExtensionOptions& options) const;

  const Eigen::MatrixXd& embedding() const { return embedding_; }
  Eigen::Index size() const { return points_.rows(); }

 private:
  PointMatrix points_;
  SequenceLayout layout_;
  NeighborhoodGraph graph_;
  Eigen::MatrixXd embedding_;
  Eigen::VectorXd mean_squared_;  // μ
  Eigen::MatrixXd projection_;    // ½ (YᵀY)⁻¹ Yᵀ, d × N
};

}  // namespace mv
