#pragma once
// Geodesic distances (Isomap step 2): shortest paths in the neighbourhood graph from every
// source, by Dijkstra with a binary heap on the CSR graph (geodesics.cpp says why that heap).
// Sources run in waves of fixed size, in parallel (TBB) inside a wave, each worker with one
// O(N) workspace, so the memory beyond the N×N float32 result is O(threads·N + edges).
// Symmetry saves work: a source already knows its distances to every vertex of an earlier
// wave and searches only the others, seeded across the boundary. Paths are summed in
// double and rounded to float; known distances enter the seeds as their float values, so an
// entry differs from a plain double Dijkstra by a few float ulps (measured: at most
// 2.3e-7 relative, mean 1.6e-8, at N = 8000 with 125 waves; in the worst case the bound
// grows with the number of waves). The result is exactly symmetric.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "engine/manifold/matrix_types.hpp"
#include "engine/manifold/neighborhood_graph.hpp"

namespace mv {

struct GeodesicOptions {
  /// Sources per wave; ≥ 1. Sources of one wave run in parallel and cannot use each other's
  /// rows, so small waves save more work and large ones keep more threads busy: about
  /// 8 × threads is right. The wave size (not the thread count) fixes the exact result.
  int source_block = 64;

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
GeodesicResult geodesic_distances(const NeighborhoodGraph& graph, const GeodesicOptions& options = {});

/// Shortest paths from one source into `out` (N entries, +∞ when unreachable): the serial
/// kernel, exposed for tests and benchmarks.
void single_source_distances(const NeighborhoodGraph& graph, Eigen::Index source, float* out);

/// single_source_distances many times over one graph (the incremental update's rows that are
/// run again): the graph is compacted once, not per call, and each thread keeps its own
/// workspace, so run() may be called from parallel loops.
class SingleSourcePaths {
 public:
  explicit SingleSourcePaths(const NeighborhoodGraph& graph);
  ~SingleSourcePaths();
  SingleSourcePaths(const SingleSourcePaths&) = delete;
  SingleSourcePaths& operator=(const SingleSourcePaths&) = delete;
  /// `out`: N entries, +∞ when unreachable.
  void run(Eigen::Index source, float* out) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Rows of the geodesic matrix for `sources` only (|sources| × N, +∞ when unreachable), one
/// Dijkstra per source in parallel: what an out-of-sample point needs from its neighbours.
GeodesicMatrix geodesic_rows(const NeighborhoodGraph& graph, const std::vector<Eigen::Index>& sources);

/// Mean over j of D(i, j)² for every i, a row at a time (O(threads·N) memory, no N×N
/// matrix): the column means of the squared geodesics that classical MDS centres with.
/// Summed in double in index order, so the result does not depend on the thread count.
/// Throws std::invalid_argument on a disconnected graph.
Eigen::VectorXd mean_squared_geodesics(const NeighborhoodGraph& graph);

}  // namespace mv
