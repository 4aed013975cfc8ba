#pragma once
// The neighbourhood graph D of Isomap step 1, as a symmetric sparse graph (CSR). Directed
// edges come in three kinds, applied in this order per directed pair (method notes):
//   spatial  — i → j for j ∈ nbhd(i), weight = distance;
//   temporal — WTN i ↔ i+1: replaces a spatial edge on the same pair, in both directions;
//   common   — CTN x → y: weight becomes min(current, given).
// The graph is then symmetrised by the elementwise minimum of the two directions (a missing
// direction counts as ∞), which is also how shortest paths on scikit-learn's directed kNN
// graph treat it.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "engine/manifold/neighbors.hpp"
#include "engine/manifold/temporal_neighbors.hpp"

namespace mv {

/// Symmetric weighted graph: the neighbours of v are columns[row_offsets[v] ..
/// row_offsets[v+1]), sorted by index, with weights; every edge is stored in both rows with
/// the same weight; no self loops.
struct NeighborhoodGraph {
  std::vector<Eigen::Index> row_offsets{0};
  std::vector<Eigen::Index> columns;
  std::vector<double> weights;

  Eigen::Index vertex_count() const { return static_cast<Eigen::Index>(row_offsets.size()) - 1; }
  /// Undirected edges (each stored twice).
  Eigen::Index edge_count() const { return static_cast<Eigen::Index>(columns.size()) / 2; }
  /// Weight of the edge (a, b), or +∞ when there is none.
  double weight(Eigen::Index a, Eigen::Index b) const;
};

/// The directed edges the graph is built from (see the file comment for the rules).
struct GraphEdges {
  std::vector<DirectedEdge> spatial;
  std::vector<DirectedEdge> temporal;
  std::vector<DirectedEdge> common;
};

/// Spatial edges of neighbourhoods: i → j for every j ∈ nbhd(i), weighted by distance.
std::vector<DirectedEdge> spatial_edges(const Neighborhoods& neighborhoods);

/// Builds the symmetric graph on `vertex_count` vertices. Throws std::invalid_argument on
/// an endpoint out of range, a self loop, or a weight that is negative or not finite.
NeighborhoodGraph build_neighborhood_graph(Eigen::Index vertex_count, const GraphEdges& edges);

/// The graph with undirected `links` added; where an edge exists already, the smaller
/// weight is kept.
NeighborhoodGraph add_links(const NeighborhoodGraph& graph, std::span<const PointLink> links);

/// Connected components of the graph (numbered in order of their smallest vertex).
Components graph_components(const NeighborhoodGraph& graph);

}  // namespace mv
