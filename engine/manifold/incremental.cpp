#include "engine/manifold/incremental.hpp"

#include <tbb/enumerable_thread_specific.h>
#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine/manifold/internal/row_repair.hpp"

namespace mv {

namespace {

struct Edge {
  Eigen::Index a;
  Eigen::Index b;
  double weight;
};

/// Relative slack of the tightness test: an edge within it of a shortest path counts as on
/// it (a false positive only costs a recompute; a false "not on it" keeps a distance that is
/// now too short). Stored distances are floats, 2^-24 relative each, but 2^-22 was measured
/// too tight: on 20 generated sessions (perf/global_append.sh) it missed lost vertices and
/// left distances up to 7 % short. 1e-6 gives 9.9e-7 there, at the slack's own bound.
constexpr double kTight = 1e-6;
/// Improvements smaller than this (relative) are not propagated: a row restored from floats
/// is up to 2^-24 above its double value everywhere, and chasing those roundings would
/// settle most of the row again for nothing.
constexpr double kMargin = 0x1.0p-22;

bool tight(double da, double db, double w) { return da + w <= db * (1.0 + kTight); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

IncrementalGeodesicResult incremental_geodesic_distances(const NeighborhoodGraph& old_graph,
                                                         const GeodesicStore& old_distances,
                                                         const NeighborhoodGraph& new_graph, GeodesicStore& out,
                                                         const GeodesicOptions& options, double rerun_fraction) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("GeodesicOptions: " + why);
  if (!(rerun_fraction >= 0)) {
    throw std::invalid_argument("incremental_geodesic_distances: rerun_fraction = " + std::to_string(rerun_fraction) +
                                "; violated: rerun_fraction >= 0");
  }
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
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Eigen::Index> new_sources(static_cast<size_t>(n_new));
  for (Eigen::Index x = 0; x < n_new; ++x) new_sources[static_cast<size_t>(x)] = n_old + x;
  GeodesicMatrix new_rows = geodesic_rows(new_graph, new_sources);
  for (Eigen::Index i = 0; i < n_new; ++i) {
    for (Eigen::Index j = i + 1; j < n_new; ++j) {
      const float m = std::min(new_rows(i, n_old + j), new_rows(j, n_old + i));
      new_rows(i, n_old + j) = m;
      new_rows(j, n_old + i) = m;
    }
  }
  result.new_sources = n_new;
  // Their old columns, one contiguous row per old source (the old rows' new columns).
  GeodesicMatrix new_columns = new_rows.leftCols(n_old).transpose();
  result.new_rows_s = seconds_since(t0);

  // Rows of the old sources, block by block.
  std::atomic<Eigen::Index> recomputed{0}, rerun{0}, shortened{0}, lost_total{0};
  const double rerun_above = rerun_fraction * static_cast<double>(n_old);
  struct Workspace {
    internal::RowRepair repair;
    std::vector<Eigen::Index> lost;
  };
  tbb::enumerable_thread_specific<Workspace> workspaces([&] { return Workspace{internal::RowRepair(n), {}}; });
  const Eigen::Index block = options.source_block;
  GeodesicMatrix old_rows, rows;
  for (Eigen::Index begin = 0; begin < n_old; begin += block) {
    const Eigen::Index count = std::min(block, n_old - begin);
    t0 = std::chrono::steady_clock::now();
    old_rows.resize(count, n_old);
    old_distances.read_block(begin, 0, old_rows);
    rows.resize(count, n);
    result.store_s += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    mv::parallel_for(Eigen::Index{0}, count, [&](Eigen::Index r) {
      const Eigen::Index s = begin + r;
      Workspace& work = workspaces.local();
      internal::RowRepair& d = work.repair;
      float* row = rows.row(r).data();
      std::copy_n(old_rows.row(r).data(), n_old, row);
      std::copy_n(new_columns.row(s).data(), n_new, row + n_old);
      d.begin(row);
      // Vertices whose shortest paths from s all used a removed or lengthened edge
      // (Ramalingam & Reps): in increasing distance, a candidate stays when some
      // unaffected vertex closer to s still supports it over an edge of the new graph.
      std::vector<Eigen::Index>& lost = work.lost;
      lost.clear();
      auto& candidates = d.scratch_queue();
      candidates.clear();
      auto push = [&](double dv, Eigen::Index v) {
        candidates.emplace_back(dv, static_cast<std::uint32_t>(v));
        std::push_heap(candidates.begin(), candidates.end(), std::greater<>());
      };
      for (const Edge& e : raised) {
        const double da = d.value(e.a), db = d.value(e.b);
        if (tight(da, db, e.weight)) push(db, e.b);
        if (tight(db, da, e.weight)) push(da, e.a);
      }
      bool run_again = false;
      while (!candidates.empty() && !run_again) {
        std::pop_heap(candidates.begin(), candidates.end(), std::greater<>());
        const double dv = candidates.back().first;
        const Eigen::Index v = candidates.back().second;
        candidates.pop_back();
        if (d.affected(v) || v == s) continue;
        bool supported = false;
        for (auto f = new_graph.row_offsets[static_cast<size_t>(v)]; f < new_graph.row_offsets[static_cast<size_t>(v) + 1]; ++f) {
          const Eigen::Index u = new_graph.columns[static_cast<size_t>(f)];
          const double du = d.value(u);
          if (du < dv && !d.affected(u) && tight(du, dv, new_graph.weights[static_cast<size_t>(f)])) {
            supported = true;
            break;
          }
        }
        if (supported) continue;
        d.mark_affected(v);
        lost.push_back(v);
        run_again = static_cast<double>(lost.size()) > rerun_above;
        // Its children in the old shortest-path DAG become candidates.
        for (auto e = old_graph.row_offsets[static_cast<size_t>(v)]; e < old_graph.row_offsets[static_cast<size_t>(v) + 1]; ++e) {
          const Eigen::Index t = old_graph.columns[static_cast<size_t>(e)];
          if (!d.affected(t) && tight(dv, d.value(t), old_graph.weights[static_cast<size_t>(e)])) push(d.value(t), t);
        }
      }
      if (run_again) {
        // Nothing was set in the repair yet: the row is still the old one, so it is run
        // again whole; its new columns stay the new rows' (the matrix stays symmetric).
        single_source_distances(new_graph, s, row);
        std::copy_n(new_columns.row(s).data(), n_new, row + n_old);
        Eigen::Index changed = 0;
        for (Eigen::Index v = 0; v < n_old; ++v) changed += row[v] != old_rows(r, v);
        shortened += changed;
        ++recomputed;
        ++rerun;
        return;
      }
      if (!lost.empty()) ++recomputed;
      lost_total += static_cast<Eigen::Index>(lost.size());
      for (const Eigen::Index v : lost) d.set(v, std::numeric_limits<double>::infinity());
      // Affected vertices restart from their unaffected neighbours; then every improvement
      // from the new vertices and the shortened edges propagates.
      for (const Eigen::Index v : lost) {
        for (auto f = new_graph.row_offsets[static_cast<size_t>(v)]; f < new_graph.row_offsets[static_cast<size_t>(v) + 1]; ++f) {
          const Eigen::Index u = new_graph.columns[static_cast<size_t>(f)];
          if (!d.affected(u)) d.offer(v, d.value(u) + new_graph.weights[static_cast<size_t>(f)], 0.0);
        }
      }
      for (const Edge& e : crossing) d.offer(e.b, d.value(e.a) + e.weight, 0.0);
      for (const Edge& e : lowered) {
        d.offer(e.b, d.value(e.a) + e.weight, 0.0);
        d.offer(e.a, d.value(e.b) + e.weight, 0.0);
      }
      d.settle(new_graph, 0, n_old, kMargin);
      shortened += d.finish(n_old);
    });
    result.old_rows_s += seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    out.write_rows(begin, rows);
    result.store_s += seconds_since(t0);
  }
  t0 = std::chrono::steady_clock::now();
  for (Eigen::Index begin = 0; begin < n_new; begin += block) {
    const Eigen::Index count = std::min(block, n_new - begin);
    out.write_rows(n_old + begin, new_rows.middleRows(begin, count));
  }
  result.store_s += seconds_since(t0);
  result.lost_entries = lost_total.load();
  result.recomputed_sources = recomputed.load();
  result.rerun_sources = rerun.load();
  result.updated_sources = n_old - result.recomputed_sources;
  result.shortened_entries = shortened.load();
  result.status = GeodesicStatus::ok;
  result.message.clear();
  return result;
}

}  // namespace mv
