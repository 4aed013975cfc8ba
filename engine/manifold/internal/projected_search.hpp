#pragma once
// Neighbour candidates from projection bounds (projection_bounds.hpp) instead of Gram tiles
// over all pairs. For every point i:
//   1. the projected squared distance s̃(i, j) to every j (16 multiply-adds per pair);
//   2. k-nearest: the k points of smallest s̃ get their exact distance, and the k-th
//      smallest of those bounds the k-th neighbour's squared distance (L); epsilon-ball:
//      L = ε²;
//   3. every j whose s̃ admits a squared distance ≤ L (admit_threshold) gets its exact
//      distance and becomes a candidate.
// Every neighbour is among the candidates, so the decision on them gives the same
// neighbourhoods as candidates from all pairs. Exact distances straight away, rather than
// float bounds first: only a few pairs per point remain, and each is read once.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "engine/manifold/internal/projection_bounds.hpp"
#include "engine/manifold/matrix_types.hpp"

namespace mv::internal {

/// A point that may be a neighbour: bounds on its squared distance, and the exact one when
/// known (NaN otherwise).
struct Candidate {
  double lower;
  double upper;
  Eigen::Index index;
  double exact = std::numeric_limits<double>::quiet_NaN();
};

struct ProjectedSearchRequest {
  /// k ≥ 1 for k-nearest; 0 for the epsilon ball of squared radius `limit`.
  size_t k = 0;
  double limit = 0;
  /// [begin, end) of the points excluded for i (itself and its trivial window).
  std::function<std::pair<Eigen::Index, Eigen::Index>(Eigen::Index)> excluded;
};

/// Fills candidates[i] for every point and returns true; or returns false (candidates
/// unspecified) once more than N²/16 candidates are needed, when the float Gram product
/// over all pairs costs less. The answer does not depend on the thread count.
bool projected_candidates(const Eigen::Ref<const PointMatrix>& points, const ProjectionBounds& bounds,
                          const ProjectedSearchRequest& request, std::vector<std::vector<Candidate>>& candidates);

}  // namespace mv::internal
