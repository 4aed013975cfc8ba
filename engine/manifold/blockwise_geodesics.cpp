#include "engine/manifold/blockwise_geodesics.hpp"

#include <tbb/enumerable_thread_specific.h>
#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "engine/manifold/internal/path_search.hpp"

namespace mv {

namespace {

struct BoundaryEdge {
  Eigen::Index from;
  Eigen::Index to;
  double weight;
};

std::string disconnected_message(const Components& components) {
  std::vector<Eigen::Index> sizes = components.sizes;
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  std::string list;
  for (size_t c = 0; c < std::min<size_t>(sizes.size(), 10); ++c) list += (c ? ", " : "") + std::to_string(sizes[c]);
  if (sizes.size() > 10) list += ", ...";
  return "the neighbourhood graph has " + std::to_string(components.count()) + " connected components (sizes " + list +
         "); geodesic distances between them are infinite. Raise k (or epsilon), or join the components by their "
         "shortest links (join_components)";
}

}  // namespace

BlockwiseGeodesicResult blockwise_geodesic_distances(const NeighborhoodGraph& graph, GeodesicStore& store,
                                                     const GeodesicOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("GeodesicOptions: " + why);
  }
  const Eigen::Index n = graph.vertex_count();
  if (store.points() != n) {
    throw std::invalid_argument("blockwise_geodesic_distances: store holds " + std::to_string(store.points()) +
                                " points, graph has " + std::to_string(n));
  }
  BlockwiseGeodesicResult result;
  result.components = graph_components(graph);
  if (result.components.count() > 1) {
    result.status = GeodesicStatus::disconnected_graph;
    result.message = disconnected_message(result.components);
    return result;
  }
  const Eigen::Index block = options.source_block;
  tbb::enumerable_thread_specific<internal::PathSearch> searches([&] { return internal::PathSearch(n); });
  GeodesicMatrix rows;
  GeodesicMatrix slab;  // D(u, s) for u < begin, s in the block: rows of earlier blocks
  std::vector<BoundaryEdge> boundary;
  for (Eigen::Index begin = 0; begin < n; begin += block) {
    const Eigen::Index end = std::min(n, begin + block);
    const Eigen::Index count = end - begin;
    rows.resize(count, n);
    slab.resize(begin, count);
    if (begin > 0) store.read_block(0, begin, slab);
    for (Eigen::Index s = 0; s < count; ++s) {
      for (Eigen::Index u = 0; u < begin; ++u) rows(s, u) = slab(u, s);
    }
    boundary.clear();
    for (Eigen::Index u = 0; u < begin; ++u) {
      for (auto e = graph.row_offsets[static_cast<size_t>(u)]; e < graph.row_offsets[static_cast<size_t>(u) + 1]; ++e) {
        const Eigen::Index v = graph.columns[static_cast<size_t>(e)];
        if (v >= begin) boundary.push_back({u, v, graph.weights[static_cast<size_t>(e)]});
      }
    }
    mv::parallel_for(Eigen::Index{0}, count, [&](Eigen::Index s) {
      internal::PathSearch& search = searches.local();
      std::vector<double>& d = search.distance();
      std::fill(d.begin() + begin, d.end(), std::numeric_limits<double>::infinity());
      float* row = rows.row(s).data();
      // Seed every unknown vertex with its best boundary value first (as geodesics.cpp
      // does), then the source; the fixed point is the same whatever the order.
      for (const BoundaryEdge& e : boundary) {
        const double candidate = static_cast<double>(row[e.from]) + e.weight;
        if (candidate < d[static_cast<size_t>(e.to)]) d[static_cast<size_t>(e.to)] = candidate;
      }
      d[static_cast<size_t>(begin + s)] = 0.0;
      for (Eigen::Index v = begin; v < n; ++v) {
        const double value = d[static_cast<size_t>(v)];
        if (value < std::numeric_limits<double>::infinity()) {
          d[static_cast<size_t>(v)] = std::numeric_limits<double>::infinity();
          search.offer(v, value);
        }
      }
      search.settle(graph, begin, n);
      for (Eigen::Index v = begin; v < n; ++v) row[v] = static_cast<float>(d[static_cast<size_t>(v)]);
    });
    for (Eigen::Index i = 0; i < count; ++i) {
      for (Eigen::Index j = i + 1; j < count; ++j) {
        const float m = std::min(rows(i, begin + j), rows(j, begin + i));
        rows(i, begin + j) = m;
        rows(j, begin + i) = m;
      }
    }
    store.write_rows(begin, rows);
    ++result.blocks;
  }
  result.status = GeodesicStatus::ok;
  result.message.clear();
  return result;
}

}  // namespace mv
