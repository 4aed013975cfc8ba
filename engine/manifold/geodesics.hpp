#pragma once
// Geodesic distances (Isomap step 2): shortest paths in the neighbourhood graph from every
// source, by Dijkstra with a binary heap on the CSR graph (geodesics.cpp says why that heap). Sources run in parallel
// (TBB) in fixed blocks, each block with one O(N) workspace, so the memory beyond the
// N×N float32 result is O(threads·N). Paths are summed in double and rounded once to float;
// the result is then made exactly symmetric (the minimum of the two directions, which can
// differ in the last bit because a path is summed from either end).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/neighborhood_graph.hpp"

namespace mv {

struct GeodesicOptions {
  /// Sources per task; ≥ 1. Small blocks balance the load; large ones amortise scheduling.
  int source_block = 32;

  std::string Validate() const;
};

enum class GeodesicStatus {
  /// Not computed yet.
  not_run,
  /// All distances finite.
  ok,
  /// The graph has more than one connected component; no distances computed.
  disconnected_graph,
};
std::string_view to_string(GeodesicStatus status);

struct GeodesicResult {
  GeodesicStatus status = GeodesicStatus::not_run;
  /// "was not called", "" when ok, or what went wrong (e.g. "the neighbourhood graph has 3
  /// connected components (sizes 50, 30, 20); ...").
  std::string message = "was not called";
  /// Components of the graph (always filled).
  Components components;
  /// N×N, row s = distances from s; empty unless status is ok.
  GeodesicMatrix distances;
};

/// All-pairs shortest paths. A disconnected graph is a status, not an exception: the
/// caller decides (more neighbours, join the components).
GeodesicResult geodesic_distances(const NeighborhoodGraph& graph,
                                  const GeodesicOptions& options = {});

/// Shortest paths from one source into `out` (N entries, +∞ when unreachable): the serial
/// kernel, exposed for tests and benchmarks.
void single_source_distances(const NeighborhoodGraph& graph, Eigen::Index source, float* out);

}  // namespace mv
