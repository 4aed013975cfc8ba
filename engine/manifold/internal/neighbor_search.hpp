#pragma once
// The two candidate searches behind find_neighborhoods(), selectable for tests and
// benchmarks: float Gram tiles over all pairs, or projection bounds
// (projected_search.hpp), which fall back to the tiles when they prune too little. Both
// give the same neighbourhoods.

#include "engine/manifold/neighbors.hpp"

namespace mv::internal {

enum class CandidateSearch {
  /// Projection for at least 256 points, otherwise all pairs.
  automatic,
  all_pairs,
  projected,
};

/// find_neighborhoods() with the search chosen; *projected (when given) tells whether the
/// projection bounds found the candidates.
Neighborhoods find_neighborhoods(const Eigen::Ref<const PointMatrix>& points, const SequenceLayout& layout,
                                 const NeighborhoodOptions& options, CandidateSearch search, bool* projected = nullptr);

}  // namespace mv::internal
