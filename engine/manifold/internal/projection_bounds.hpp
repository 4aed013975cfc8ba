#pragma once
// Lower bounds on pairwise distances from the points' projections onto a few directions,
// so the neighbour search can skip most pairs without a Gram product over all of them.
//
// Why: motion segments (and most data Isomap is run on) lie near a low-dimensional
// subspace, so the distance between projections onto a handful of directions spanned by
// the data is close to the full distance. A pair whose projected distance already exceeds
// what a neighbour may have is no neighbour; only the few remaining pairs need the full
// 2700-dimensional dot product. Exactness does not depend on how good the directions are,
// only the speed does.
//
// Directions: kDirections rows of the centred data taken at evenly spaced indices,
// orthonormalised in double (modified Gram–Schmidt, twice); a row (nearly) in the span of
// the earlier ones is skipped. Deterministic. Projections are computed in double from the
// points as given (no float copy of the data) and stored as float.
//
// Bound. With Q the directions (rows q_c), μ the mean, p̂_i = Q x_i − Q μ in double and
// p̃_i = fl32(p̂_i):
//   ‖p̃_i − Q (x_i − μ)‖ ≤ e_i = u·‖p̂_i‖ + γ_D·‖Q‖_F·(‖x_i‖ + ‖μ‖)   (float rounding; the
//                                                                     double dot products)
//   ‖Q v‖ ≤ √(1 + δ)·‖v‖,  δ = ‖Q Qᵀ − I‖_F                          (Q orthonormal up to
//                                                                     rounding)
// and the float sum s̃ of r non-negative squares is within γ_{r+2} of ‖p̃_i − p̃_j‖². So
// ‖x_i − x_j‖² ≤ L implies s̃ ≤ (1 + γ_{r+2})·(√L·√(1 + δ) + e_i + max e)²: admit_threshold.
// The maximum over j makes it one threshold per row; it is small next to neighbour
// distances (a relative 6e-8 of the projections' size).

#include <Eigen/Core>
#include <vector>

#include "engine/manifold/matrix_types.hpp"

namespace mv::internal {

class ProjectionBounds {
 public:
  /// 16 directions: on 2700-dimensional motion-like data (perf/peers) they leave about 9
  /// candidates for 8 neighbours, and the projected distances of a row cost 16 multiply-adds
  /// per pair instead of 2700.
  static constexpr Eigen::Index kDirections = 16;

  /// The points must stay alive and unchanged while the bounds are used.
  explicit ProjectionBounds(const Eigen::Ref<const PointMatrix>& points);

  /// False when the data gives no direction (all points equal) or is too large in magnitude
  /// for float projections: then the bounds must not be used.
  bool usable() const { return directions_ > 0 && usable_; }
  Eigen::Index directions() const { return directions_; }
  /// Values written by projected_row(): the point count rounded up to 16.
  Eigen::Index width() const { return width_; }

  /// out[j] = s̃(i, j), the float squared distance between the projections of i and j, for
  /// j < width() (entries past the point count are meaningless).
  void projected_row(Eigen::Index i, float* out) const;

  /// Every point, ordered along a Z-order curve of its first three projected coordinates:
  /// consecutive points are near each other, so their neighbours' rows stay in cache.
  std::vector<Eigen::Index> locality_order() const;

  /// The largest s̃(i, j) of any j with exact ‖x_i − x_j‖² ≤ limit (rounded up to a float;
  /// FLT_MAX when larger).
  float admit_threshold(Eigen::Index i, double limit) const;

 private:
  Eigen::Index points_ = 0;
  Eigen::Index directions_ = 0;
  Eigen::Index width_ = 0;
  bool usable_ = true;
  std::vector<float> columns_;  // directions × width: projections, column j = point j
  std::vector<double> error_;   // e_i
  double max_error_ = 0;
  double orthonormality_ = 1;  // √(1 + δ)
  double spread_gamma_ = 0;    // γ_{r+2}
};

}  // namespace mv::internal
