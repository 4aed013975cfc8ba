#pragma once
// Block-wise geodesic distances: all-pairs shortest paths computed block of sources by
// block of sources, each finished block of rows handed to a GeodesicStore (which can be a
// chunked HDF5 dataset), so memory is O(block · N + edges), not N².
//
// The same scheme as geodesic_distances() (geodesics.hpp): before block [b, e) the rows of
// all earlier sources are stored, so by symmetry a source of the block knows its distances
// to every vertex < b (read back from the store as a b × block column slab) and searches the
// other vertices only, seeded across the boundary; inside a block the smaller of the two
// directions is kept. With block = GeodesicOptions::source_block the seeds, the fixed point
// Dijkstra reaches and so every float are those of geodesic_distances(): the result is
// identical, not merely close (tested).

#include <Eigen/Core>
#include <string>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/neighborhood_graph.hpp"

namespace mv {

struct BlockwiseGeodesicResult {
  GeodesicStatus status = GeodesicStatus::not_run;
  /// "" when ok, otherwise what went wrong (as GeodesicResult::message).
  std::string message = "was not called";
  Components components;
  /// Blocks of sources written to the store.
  Eigen::Index blocks = 0;
};

/// All-pairs shortest paths of `graph` into `store` (store.points() == vertices), blocks of
/// options.source_block sources. A disconnected graph is a status; nothing is written.
BlockwiseGeodesicResult blockwise_geodesic_distances(const NeighborhoodGraph& graph, GeodesicStore& store,
                                                     const GeodesicOptions& options = {});

}  // namespace mv
