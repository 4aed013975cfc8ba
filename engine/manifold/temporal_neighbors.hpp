#pragma once
// The temporal part of spatio-temporal Isomap (paper §3.1, method notes "ST-Isomap").
//
// Weighted Temporal Neighbors (WTN): the adjacent temporal neighbours i−1 and i+1 join the
// neighbourhood of i, never across a sequence break; the edge i↔i+1 weighs D/c_atn (D the
// spatial distance), or D when c_atn < 0, and replaces a spatial edge on the same pair.
//
// Common Temporal Neighbors (CTN): x and y are CTN when y ∈ nbhd(x) and y+1 ∈ nbhd(x+1),
// nbhd being the spatial (nontrivial) neighbourhood; x+1 and y+1 must be in the sequences
// of x and y. The edge (x, y) then weighs min(current weight, D/c_ctn): when WTN and CTN
// both hold, both reductions apply and the smaller weight wins. Points joined by a path of
// CTN pairs form a CTN connected component, the raw material of primitive feature groups.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "engine/manifold/neighbors.hpp"
#include "engine/manifold/sequences.hpp"

namespace mv {

struct TemporalNeighborOptions {
  /// Divisor of the distance between adjacent temporal neighbours; a negative value keeps
  /// their spatial distance (the paper's flag, used for primitives). Must not be 0.
  /// Default 1: adjacent frames are linked at their spatial distance either way.
  double c_atn = 1.0;
  /// Divisor of the distance between common temporal neighbours; ≥ 1 (1 = no reduction).
  /// Large values (the paper: "significantly large"; method notes: 100 for primitives,
  /// 1000 for behaviors) collapse CTN connected components in the embedding.
  double c_ctn = 100.0;

  /// "" when valid, otherwise "field = value; violated: condition".
  std::string Validate() const;
};

/// A directed weighted edge of the neighbourhood graph.
struct DirectedEdge {
  Eigen::Index from = 0;
  Eigen::Index to = 0;
  double weight = 0.0;
};

/// WTN edges i → i+1 for every i with a successor in its sequence, weighted by
/// `adjacent_distance(i)` / c_atn (or unchanged for c_atn < 0). One directed edge per pair;
/// the graph builder applies it to both directions.
std::vector<DirectedEdge> weighted_temporal_edges(const Eigen::Ref<const PointMatrix>& points,
                                                  const SequenceLayout& layout, const TemporalNeighborOptions& options);

/// CTN pairs (x, y), directed, sorted by (x, y): y ∈ nbhd(x), y+1 ∈ nbhd(x+1), both
/// successors inside their sequences.
std::vector<std::pair<Eigen::Index, Eigen::Index>> common_temporal_neighbors(const Neighborhoods& neighborhoods,
                                                                             const SequenceLayout& layout);

/// CTN edges x → y weighted D(x, y)/c_ctn, D taken from the neighbourhood, one per pair.
std::vector<DirectedEdge> common_temporal_edges(const Neighborhoods& neighborhoods,
                                                const std::vector<std::pair<Eigen::Index, Eigen::Index>>& pairs,
                                                const TemporalNeighborOptions& options);

/// Connected components of points under a set of links (CTN pairs here; graph edges too).
struct Components {
  /// Component of every point; components are numbered in order of their smallest point.
  std::vector<Eigen::Index> component_of;
  /// Points per component.
  std::vector<Eigen::Index> sizes;

  Eigen::Index count() const { return static_cast<Eigen::Index>(sizes.size()); }
  /// Components with more than one point.
  Eigen::Index non_singleton_count() const;
};

/// Components of `n` points joined by `pairs` (each pair joins its two points).
Components link_components(Eigen::Index n, const std::vector<std::pair<Eigen::Index, Eigen::Index>>& pairs);

}  // namespace mv
