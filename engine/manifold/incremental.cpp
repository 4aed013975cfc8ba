#include "engine/manifold/incremental.hpp"

#include <tbb/enumerable_thread_specific.h>
#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <queue>
#include <utility>
#include <stdexcept>
#include <vector>

#include "engine/manifold/internal/path_search.hpp"

namespace mv {

namespace {

struct Edge {
  Eigen::Index a;
  Eigen::Index b;
  double weight;
};

/// Relative slack of the tightness test: stored distances are floats (2^-24 relative), so
/// an edge within 1e-6 of a shortest path counts as on it (a false positive only costs a
/// recompute).
constexpr double kTight = 1e-6;

bool tight(double da, double db, double w) { return da + w <= db * (1.0 + kTight); }

}  // namespace

IncrementalGeodesicResult incremental_geodesic_distances(const NeighborhoodGraph& old_graph,
                                                         const GeodesicStore& old_distances,
                                                         const NeighborhoodGraph& new_graph, GeodesicStore& out,
                                                         const GeodesicOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("GeodesicOptions: " + why);
  const Eigen::Index n_old = old_graph.vertex_count();
  const Eigen::Index n = new_graph.vertex_count();
  if (n < n_old || old_distances.points() != n_old || out.points() != n) {
    throw std::invalid_argument("incremental_geodesic_distances: old graph " + std::to_string(n_old) + ", old distances " +
                                std::to_string(old_distances.points()) + ", new graph " + std::to_string(n) +
                                ", output " + std::to_string(out.points()) +
                                " points; expected new >= old, distances of the old graph, output of the new");
  }
  IncrementalGeodesicResult result;
  if (const Components c = graph_components(new_graph); c.count() > 1) {
    result.status = GeodesicStatus::disconnected_graph;
    result.message = "the new neighbourhood graph has " + std::to_string(c.count()) + " connected components";
    return result;
  }
  // What changed among the old vertices (each undirected edge once, a < b).
  std::vector<Edge> raised, lowered, crossing;
  for (Eigen::Index u = 0; u < n_old; ++u) {
    size_t e = static_cast<size_t>(old_graph.row_offsets[static_cast<size_t>(u)]);
    const size_t e_end = static_cast<size_t>(old_graph.row_offsets[static_cast<size_t>(u) + 1]);
    size_t f = static_cast<size_t>(new_graph.row_offsets[static_cast<size_t>(u)]);
    const size_t f_end = static_cast<size_t>(new_graph.row_offsets[static_cast<size_t>(u) + 1]);
    // The new row's columns ≥ n_old (its tail) are edges to new vertices.
    size_t f_old_end = f;
    while (f_old_end < f_end && new_graph.columns[f_old_end] < n_old) ++f_old_end;
    for (size_t g = f_old_end; g < f_end; ++g) crossing.push_back({new_graph.columns[g], u, new_graph.weights[g]});
    while (e < e_end || f < f_old_end) {
      const Eigen::Index vo = e < e_end ? old_graph.columns[e] : n;
      const Eigen::Index vn = f < f_old_end ? new_graph.columns[f] : n;
      if (vo < vn) {
        if (vo > u) raised.push_back({u, vo, old_graph.weights[e]});
        ++e;
      } else if (vn < vo) {
        if (vn > u) lowered.push_back({u, vn, new_graph.weights[f]});
        ++f;
      } else {
        if (vo > u && new_graph.weights[f] > old_graph.weights[e]) raised.push_back({u, vo, old_graph.weights[e]});
        if (vo > u && new_graph.weights[f] < old_graph.weights[e]) lowered.push_back({u, vo, new_graph.weights[f]});
        ++e;
        ++f;
      }
    }
  }
  result.raised_edges = static_cast<Eigen::Index>(raised.size());
  result.lowered_edges = static_cast<Eigen::Index>(lowered.size());

  // Rows of the new sources, in full.
  const Eigen::Index n_new = n - n_old;
  GeodesicMatrix new_rows(n_new, n);
  tbb::enumerable_thread_specific<internal::PathSearch> searches([&] { return internal::PathSearch(n); });
  mv::parallel_for(Eigen::Index{0}, n_new, [&](Eigen::Index x) {
    internal::PathSearch& search = searches.local();
    search.from_source(new_graph, n_old + x);
    for (Eigen::Index v = 0; v < n; ++v) new_rows(x, v) = static_cast<float>(search.distance()[static_cast<size_t>(v)]);
  });
  for (Eigen::Index i = 0; i < n_new; ++i) {
    for (Eigen::Index j = i + 1; j < n_new; ++j) {
      const float m = std::min(new_rows(i, n_old + j), new_rows(j, n_old + i));
      new_rows(i, n_old + j) = m;
      new_rows(j, n_old + i) = m;
    }
  }
  result.new_sources = n_new;

  // Rows of the old sources, block by block.
  std::atomic<Eigen::Index> recomputed{0}, shortened{0};
  tbb::enumerable_thread_specific<std::vector<char>> marks;
  const Eigen::Index block = options.source_block;
  GeodesicMatrix old_rows, rows;
  for (Eigen::Index begin = 0; begin < n_old; begin += block) {
    const Eigen::Index count = std::min(block, n_old - begin);
    old_rows.resize(count, n_old);
    old_distances.read_block(begin, 0, old_rows);
    rows.resize(count, n);
    mv::parallel_for(Eigen::Index{0}, count, [&](Eigen::Index r) {
      const Eigen::Index s = begin + r;
      internal::PathSearch& search = searches.local();
      std::vector<double>& d = search.distance();
      const float* old_row = old_rows.row(r).data();
      for (Eigen::Index v = 0; v < n_old; ++v) d[static_cast<size_t>(v)] = old_row[v];
      for (Eigen::Index x = 0; x < n_new; ++x) d[static_cast<size_t>(n_old + x)] = new_rows(x, s);
      // Vertices whose shortest paths from s all used a removed or lengthened edge
      // (Ramalingam & Reps): in increasing distance, a candidate stays when some
      // unaffected vertex closer to s still supports it over an edge of the new graph.
      std::vector<char>& affected = marks.local();
      affected.assign(static_cast<size_t>(n_old), 0);
      std::vector<Eigen::Index> lost;
      std::priority_queue<std::pair<double, Eigen::Index>, std::vector<std::pair<double, Eigen::Index>>, std::greater<>> candidates;
      for (const Edge& e : raised) {
        const double da = d[static_cast<size_t>(e.a)], db = d[static_cast<size_t>(e.b)];
        if (tight(da, db, e.weight)) candidates.emplace(db, e.b);
        if (tight(db, da, e.weight)) candidates.emplace(da, e.a);
      }
      while (!candidates.empty()) {
        const auto [dv, v] = candidates.top();
        candidates.pop();
        if (affected[static_cast<size_t>(v)] || v == s) continue;
        bool supported = false;
        for (auto f = new_graph.row_offsets[static_cast<size_t>(v)]; f < new_graph.row_offsets[static_cast<size_t>(v) + 1]; ++f) {
          const Eigen::Index u = new_graph.columns[static_cast<size_t>(f)];
          const double du = d[static_cast<size_t>(u)];
          if (du < dv && (u >= n_old || !affected[static_cast<size_t>(u)]) && tight(du, dv, new_graph.weights[static_cast<size_t>(f)])) {
            supported = true;
            break;
          }
        }
        if (supported) continue;
        affected[static_cast<size_t>(v)] = 1;
        lost.push_back(v);
        // Its children in the old shortest-path DAG become candidates.
        for (auto e = old_graph.row_offsets[static_cast<size_t>(v)]; e < old_graph.row_offsets[static_cast<size_t>(v) + 1]; ++e) {
          const Eigen::Index t = old_graph.columns[static_cast<size_t>(e)];
          if (!affected[static_cast<size_t>(t)] && tight(dv, d[static_cast<size_t>(t)], old_graph.weights[static_cast<size_t>(e)])) {
            candidates.emplace(d[static_cast<size_t>(t)], t);
          }
        }
      }
      if (!lost.empty()) ++recomputed;
      for (const Eigen::Index v : lost) d[static_cast<size_t>(v)] = std::numeric_limits<double>::infinity();
      // Affected vertices restart from their unaffected neighbours; then every improvement
      // from the new vertices and the shortened edges propagates.
      for (const Eigen::Index v : lost) {
        for (auto f = new_graph.row_offsets[static_cast<size_t>(v)]; f < new_graph.row_offsets[static_cast<size_t>(v) + 1]; ++f) {
          const Eigen::Index u = new_graph.columns[static_cast<size_t>(f)];
          if (u >= n_old || !affected[static_cast<size_t>(u)]) search.offer(v, d[static_cast<size_t>(u)] + new_graph.weights[static_cast<size_t>(f)]);
        }
      }
      for (const Edge& e : crossing) search.offer(e.b, d[static_cast<size_t>(e.a)] + e.weight);
      for (const Edge& e : lowered) {
        search.offer(e.b, d[static_cast<size_t>(e.a)] + e.weight);
        search.offer(e.a, d[static_cast<size_t>(e.b)] + e.weight);
      }
      search.settle(new_graph, 0, n_old);
      Eigen::Index changed = 0;
      for (Eigen::Index v = 0; v < n_old; ++v) changed += static_cast<float>(d[static_cast<size_t>(v)]) != old_row[v];
      shortened += changed;
      for (Eigen::Index v = 0; v < n; ++v) rows(r, v) = static_cast<float>(d[static_cast<size_t>(v)]);
    });
    out.write_rows(begin, rows);
  }
  for (Eigen::Index begin = 0; begin < n_new; begin += block) {
    const Eigen::Index count = std::min(block, n_new - begin);
    out.write_rows(n_old + begin, new_rows.middleRows(begin, count));
  }
  result.recomputed_sources = recomputed.load();
  result.updated_sources = n_old - result.recomputed_sources;
  result.shortened_entries = shortened.load();
  result.status = GeodesicStatus::ok;
  result.message.clear();
  return result;
}

}  // namespace mv
