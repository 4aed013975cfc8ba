#pragma once
// Spatial neighbourhoods (step 1 of Isomap, paper §3): exact k-nearest neighbours or an
// epsilon-ball, Euclidean, self excluded, ties broken by the smaller index. With a
// trivial window w, points of the same sequence within w frames of a point are not its
// spatial neighbours ("nontrivial neighbours": a frame of a continuous stream is always
// near its predecessor, which is not evidence of a common structure).
//
// Method: candidates first, then exact double distances decide, so the result equals brute
// force in double. Candidates come from lower bounds on the distances by projection onto up
// to 16 directions spanned by the data (internal/projected_search.hpp; for ≥ 256 points),
// or, for fewer points and when the projection prunes too little, from float32 Gram tiles
// over all pairs with an error bound (internal/approximate_distances.hpp). Parallel (TBB);
// the result is identical for any thread count and either search.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/sequences.hpp"

namespace mv {

enum class NeighborhoodType {
  /// The k nearest (nontrivial) points: every point has exactly k neighbours.
  k_nearest,
  /// Every (nontrivial) point within distance epsilon (inclusive).
  epsilon_ball,
};
std::string_view to_string(NeighborhoodType type);
std::optional<NeighborhoodType> neighborhood_type_from_string(std::string_view text);

enum class DistanceMetric {
  /// Euclidean distance between the points as given.
  euclidean,
  /// Euclidean distance between points concatenated with their velocities (paper §3: the
  /// "phase-space distance metric"); see phase_space_points().
  phase_space,
};
std::string_view to_string(DistanceMetric metric);
std::optional<DistanceMetric> distance_metric_from_string(std::string_view text);

struct NeighborhoodOptions {
  NeighborhoodType type = NeighborhoodType::k_nearest;
  /// Neighbours per point for k_nearest; ≥ 1. The paper's primitives use 8 (method notes).
  int k = 8;
  /// Radius for epsilon_ball, in input units; > 0 (only read for epsilon_ball).
  double epsilon = 0.0;
  /// Points j of the same sequence with |i − j| ≤ trivial_window are not neighbours of i;
  /// ≥ 0. 0 (the default) excludes only the point itself: right for segments. For frames
  /// of a stream set it to about the number of frames a motion needs to change noticeably.
  int trivial_window = 0;

  /// "" when valid, otherwise "field = value; violated: condition".
  std::string Validate() const;
};

/// Neighbourhoods in compressed rows: the neighbours of i are indices[offsets[i] ..
/// offsets[i+1]), sorted by (distance, index), with their exact Euclidean distances.
struct Neighborhoods {
  std::vector<Eigen::Index> offsets{0};
  std::vector<Eigen::Index> indices;
  std::vector<double> distances;

  Eigen::Index point_count() const { return static_cast<Eigen::Index>(offsets.size()) - 1; }
  Eigen::Index entry_count() const { return static_cast<Eigen::Index>(indices.size()); }
  std::span<const Eigen::Index> neighbors_of(Eigen::Index i) const {
    return {indices.data() + offsets[static_cast<size_t>(i)], indices.data() + offsets[static_cast<size_t>(i) + 1]};
  }
  std::span<const double> distances_of(Eigen::Index i) const {
    return {distances.data() + offsets[static_cast<size_t>(i)], distances.data() + offsets[static_cast<size_t>(i) + 1]};
  }
};

/// Spatial neighbourhoods of every point (rows of `points`). Throws std::invalid_argument
/// when the options are invalid, the layout does not match, or (k_nearest) some point has
/// fewer than k points outside its trivial window.
Neighborhoods find_neighborhoods(const Eigen::Ref<const PointMatrix>& points, const SequenceLayout& layout,
                                 const NeighborhoodOptions& options);

/// Exact Euclidean distance between rows i and j.
double point_distance(const Eigen::Ref<const PointMatrix>& points, Eigen::Index i, Eigen::Index j);

/// Points concatenated with velocity_weight × their velocities, [x_i, w·v_i]. The velocity
/// is the central difference (x_{i+1} − x_{i−1})/2 inside a sequence, one-sided at its ends,
/// zero for a sequence of one point; units per index step. Never differences across a
/// sequence break.
PointMatrix phase_space_points(const Eigen::Ref<const PointMatrix>& points, const SequenceLayout& layout,
                               double velocity_weight = 1.0);

/// An undirected link between two points with its exact distance.
struct PointLink {
  Eigen::Index a = 0;
  Eigen::Index b = 0;
  double distance = 0.0;
};

/// For every pair of components (labels 0 .. component_count−1 in `component_of`), the
/// shortest link between a point of one and a point of the other (exact distance; ties by
/// the smaller endpoint pair), as scikit-learn's Isomap joins a disconnected graph. Sorted
/// by (component pair). Exact: float tiles select, double decides.
std::vector<PointLink> shortest_component_links(const Eigen::Ref<const PointMatrix>& points,
                                                const std::vector<Eigen::Index>& component_of,
                                                Eigen::Index component_count);

}  // namespace mv
