#include "engine/manifold/neighborhood_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace mv {

namespace {

/// One directed pair and its resolved weight, before symmetrisation.
struct Entry {
  Eigen::Index from;
  Eigen::Index to;
  int kind;  // 0 spatial, 1 temporal, 2 common: the order the rules apply in
  double weight;
};

void check_edge(Eigen::Index n, Eigen::Index from, Eigen::Index to, double weight) {
  if (from < 0 || from >= n || to < 0 || to >= n) {
    throw std::invalid_argument("graph edge (" + std::to_string(from) + ", " + std::to_string(to) + ") outside [0, " +
                                std::to_string(n) + ")");
  }
  if (from == to) {
    throw std::invalid_argument("graph edge (" + std::to_string(from) + ", " + std::to_string(to) + ") is a self loop");
  }
  if (!(weight >= 0.0) || !std::isfinite(weight)) {
    throw std::invalid_argument("graph edge (" + std::to_string(from) + ", " + std::to_string(to) + ") has weight " +
                                std::to_string(weight) + "; expected finite and >= 0");
  }
}

/// Symmetric CSR from undirected (a < b, weight) entries, duplicates reduced by minimum.
NeighborhoodGraph from_undirected(Eigen::Index n, std::vector<std::tuple<Eigen::Index, Eigen::Index, double>>& pairs) {
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::tuple<Eigen::Index, Eigen::Index, double>> unique;
  unique.reserve(pairs.size());
  for (const auto& p : pairs) {
    // Sorted by (a, b, weight): the first of a run is the minimum.
    if (!unique.empty() && std::get<0>(unique.back()) == std::get<0>(p) &&
        std::get<1>(unique.back()) == std::get<1>(p)) {
      continue;
    }
    unique.push_back(p);
  }
  NeighborhoodGraph graph;
  graph.row_offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& [a, b, w] : unique) {
    ++graph.row_offsets[static_cast<size_t>(a) + 1];
    ++graph.row_offsets[static_cast<size_t>(b) + 1];
  }
  for (size_t v = 0; v < static_cast<size_t>(n); ++v) {
    graph.row_offsets[v + 1] += graph.row_offsets[v];
  }
  graph.columns.resize(2 * unique.size());
  graph.weights.resize(2 * unique.size());
  std::vector<Eigen::Index> fill(graph.row_offsets.begin(), graph.row_offsets.end() - 1);
  // A row receives its neighbours in the order of the (a, b) pairs, not by index: sort
  // each row afterwards.
  for (const auto& [a, b, w] : unique) {
    const size_t at_a = static_cast<size_t>(fill[static_cast<size_t>(a)]++);
    graph.columns[at_a] = b;
    graph.weights[at_a] = w;
    const size_t at_b = static_cast<size_t>(fill[static_cast<size_t>(b)]++);
    graph.columns[at_b] = a;
    graph.weights[at_b] = w;
  }
  std::vector<std::pair<Eigen::Index, double>> row;
  for (Eigen::Index v = 0; v < n; ++v) {
    const size_t begin = static_cast<size_t>(graph.row_offsets[static_cast<size_t>(v)]);
    const size_t end = static_cast<size_t>(graph.row_offsets[static_cast<size_t>(v) + 1]);
    row.clear();
    for (size_t e = begin; e < end; ++e) row.emplace_back(graph.columns[e], graph.weights[e]);
    std::sort(row.begin(), row.end());
    for (size_t e = begin; e < end; ++e) {
      graph.columns[e] = row[e - begin].first;
      graph.weights[e] = row[e - begin].second;
    }
  }
  return graph;
}

}  // namespace

double NeighborhoodGraph::weight(Eigen::Index a, Eigen::Index b) const {
  const auto begin = columns.begin() + row_offsets[static_cast<size_t>(a)];
  const auto end = columns.begin() + row_offsets[static_cast<size_t>(a) + 1];
  const auto at = std::lower_bound(begin, end, b);
  if (at == end || *at != b) return std::numeric_limits<double>::infinity();
  return weights[static_cast<size_t>(at - columns.begin())];
}

std::vector<DirectedEdge> spatial_edges(const Neighborhoods& neighborhoods) {
  std::vector<DirectedEdge> edges;
  edges.reserve(static_cast<size_t>(neighborhoods.entry_count()));
  for (Eigen::Index i = 0; i < neighborhoods.point_count(); ++i) {
    const auto nbrs = neighborhoods.neighbors_of(i);
    const auto dists = neighborhoods.distances_of(i);
    for (size_t m = 0; m < nbrs.size(); ++m) edges.push_back({i, nbrs[m], dists[m]});
  }
  return edges;
}

NeighborhoodGraph build_neighborhood_graph(Eigen::Index vertex_count, const GraphEdges& edges) {
  std::vector<Entry> entries;
  entries.reserve(edges.spatial.size() + 2 * edges.temporal.size() + edges.common.size());
  for (const DirectedEdge& e : edges.spatial) {
    check_edge(vertex_count, e.from, e.to, e.weight);
    entries.push_back({e.from, e.to, 0, e.weight});
  }
  for (const DirectedEdge& e : edges.temporal) {
    check_edge(vertex_count, e.from, e.to, e.weight);
    entries.push_back({e.from, e.to, 1, e.weight});
    entries.push_back({e.to, e.from, 1, e.weight});
  }
  for (const DirectedEdge& e : edges.common) {
    check_edge(vertex_count, e.from, e.to, e.weight);
    entries.push_back({e.from, e.to, 2, e.weight});
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return std::tie(x.from, x.to, x.kind, x.weight) < std::tie(y.from, y.to, y.kind, y.weight);
  });
  // Resolve each directed pair: the latest of spatial/temporal sets the weight (temporal
  // replaces spatial), then common edges can only lower it.
  std::vector<std::tuple<Eigen::Index, Eigen::Index, double>> undirected;
  undirected.reserve(entries.size());
  for (size_t m = 0; m < entries.size();) {
    size_t end = m;
    double weight = std::numeric_limits<double>::infinity();
    int base_kind = -1;  // kind of the entry that set the base weight
    while (end < entries.size() && entries[end].from == entries[m].from && entries[end].to == entries[m].to) {
      const Entry& e = entries[end];
      if (e.kind == 2) {
        weight = std::min(weight, e.weight);
      } else if (e.kind > base_kind) {
        weight = e.weight;  // temporal entries sort after spatial ones: they replace them
        base_kind = e.kind;
      }
      ++end;
    }
    const Eigen::Index a = entries[m].from, b = entries[m].to;
    undirected.emplace_back(std::min(a, b), std::max(a, b), weight);
    m = end;
  }
  return from_undirected(vertex_count, undirected);
}

NeighborhoodGraph add_links(const NeighborhoodGraph& graph, std::span<const PointLink> links) {
  const Eigen::Index n = graph.vertex_count();
  std::vector<std::tuple<Eigen::Index, Eigen::Index, double>> undirected;
  undirected.reserve(static_cast<size_t>(graph.edge_count()) + links.size());
  for (Eigen::Index v = 0; v < n; ++v) {
    for (Eigen::Index e = graph.row_offsets[static_cast<size_t>(v)]; e < graph.row_offsets[static_cast<size_t>(v) + 1];
         ++e) {
      const Eigen::Index u = graph.columns[static_cast<size_t>(e)];
      if (v < u) undirected.emplace_back(v, u, graph.weights[static_cast<size_t>(e)]);
    }
  }
  for (const PointLink& link : links) {
    check_edge(n, link.a, link.b, link.distance);
    undirected.emplace_back(std::min(link.a, link.b), std::max(link.a, link.b), link.distance);
  }
  return from_undirected(n, undirected);
}

Components graph_components(const NeighborhoodGraph& graph) {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  pairs.reserve(static_cast<size_t>(graph.edge_count()));
  for (Eigen::Index v = 0; v < graph.vertex_count(); ++v) {
    for (Eigen::Index e = graph.row_offsets[static_cast<size_t>(v)]; e < graph.row_offsets[static_cast<size_t>(v) + 1];
         ++e) {
      const Eigen::Index u = graph.columns[static_cast<size_t>(e)];
      if (v < u) pairs.emplace_back(v, u);
    }
  }
  return link_components(graph.vertex_count(), pairs);
}

}  // namespace mv
