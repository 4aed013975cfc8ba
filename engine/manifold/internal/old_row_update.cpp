#include "engine/manifold/internal/old_row_update.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>

namespace mv::internal {

namespace {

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

}  // namespace

GraphChanges graph_changes(const NeighborhoodGraph& old_graph, const NeighborhoodGraph& new_graph) {
  const Eigen::Index n_old = old_graph.vertex_count(), n = new_graph.vertex_count();
  GraphChanges changes;
  for (Eigen::Index u = 0; u < n_old; ++u) {
    size_t e = static_cast<size_t>(old_graph.row_offsets[static_cast<size_t>(u)]);
    const size_t e_end = static_cast<size_t>(old_graph.row_offsets[static_cast<size_t>(u) + 1]);
    size_t f = static_cast<size_t>(new_graph.row_offsets[static_cast<size_t>(u)]);
    const size_t f_end = static_cast<size_t>(new_graph.row_offsets[static_cast<size_t>(u) + 1]);
    // The new row's columns ≥ n_old (its tail) are edges to new vertices.
    size_t f_old_end = f;
    while (f_old_end < f_end && new_graph.columns[f_old_end] < n_old) ++f_old_end;
    for (size_t g = f_old_end; g < f_end; ++g)
      changes.crossing.push_back({new_graph.columns[g], u, new_graph.weights[g]});
    while (e < e_end || f < f_old_end) {
      const Eigen::Index vo = e < e_end ? old_graph.columns[e] : n;
      const Eigen::Index vn = f < f_old_end ? new_graph.columns[f] : n;
      if (vo < vn) {
        if (vo > u) changes.raised.push_back({u, vo, old_graph.weights[e]});
        ++e;
      } else if (vn < vo) {
        if (vn > u) changes.lowered.push_back({u, vn, new_graph.weights[f]});
        ++f;
      } else {
        if (vo > u && new_graph.weights[f] > old_graph.weights[e])
          changes.raised.push_back({u, vo, old_graph.weights[e]});
        if (vo > u && new_graph.weights[f] < old_graph.weights[e])
          changes.lowered.push_back({u, vo, new_graph.weights[f]});
        ++e;
        ++f;
      }
    }
  }
  return changes;
}

OldRowUpdate::OldRowUpdate(const NeighborhoodGraph& old_graph, const NeighborhoodGraph& new_graph,
                           const GraphChanges& changes, double rerun_above)
    : old_graph_(old_graph),
      new_graph_(new_graph),
      changes_(changes),
      rerun_above_(rerun_above),
      rerun_paths_(new_graph) {}

OldRowOutcome OldRowUpdate::update(Eigen::Index s, float* row, const float* tail, Eigen::Index tail_stride,
                                   OldRowWorkspace& work) const {
  const Eigen::Index n_old = old_graph_.vertex_count();
  const NeighborhoodGraph& graph = new_graph_;
  RowRepair& d = work.repair;
  d.begin(row, n_old, tail, tail_stride);
  OldRowOutcome outcome;
  // Vertices whose shortest paths from s all used a removed or lengthened edge (Ramalingam
  // & Reps): in increasing distance, a candidate stays when some unaffected vertex closer to
  // s still supports it over an edge of the new graph.
  std::vector<Eigen::Index>& lost = work.lost;
  lost.clear();
  auto& candidates = d.scratch_queue();
  candidates.clear();
  auto push = [&](double dv, Eigen::Index v) {
    candidates.emplace_back(dv, static_cast<std::uint32_t>(v));
    std::push_heap(candidates.begin(), candidates.end(), std::greater<>());
  };
  for (const ChangedEdge& e : changes_.raised) {
    const double da = d.value(e.a), db = d.value(e.b);
    if (tight(da, db, e.weight)) push(db, e.b);
    if (tight(db, da, e.weight)) push(da, e.a);
  }
  while (!candidates.empty() && !outcome.rerun) {
    std::pop_heap(candidates.begin(), candidates.end(), std::greater<>());
    const double dv = candidates.back().first;
    const Eigen::Index v = candidates.back().second;
    candidates.pop_back();
    if (d.affected(v) || v == s) continue;
    bool supported = false;
    for (auto f = graph.row_offsets[static_cast<size_t>(v)]; f < graph.row_offsets[static_cast<size_t>(v) + 1]; ++f) {
      const Eigen::Index u = graph.columns[static_cast<size_t>(f)];
      const double du = d.value(u);
      if (du < dv && !d.affected(u) && tight(du, dv, graph.weights[static_cast<size_t>(f)])) {
        supported = true;
        break;
      }
    }
    if (supported) continue;
    d.mark_affected(v);
    lost.push_back(v);
    outcome.rerun = static_cast<double>(lost.size()) > rerun_above_;
    // Its children in the old shortest-path DAG become candidates.
    for (auto e = old_graph_.row_offsets[static_cast<size_t>(v)];
         e < old_graph_.row_offsets[static_cast<size_t>(v) + 1]; ++e) {
      const Eigen::Index t = old_graph_.columns[static_cast<size_t>(e)];
      if (!d.affected(t) && tight(dv, d.value(t), old_graph_.weights[static_cast<size_t>(e)])) push(d.value(t), t);
    }
  }
  if (outcome.rerun) {
    // Nothing was set in the repair yet: the row is still the old one, so it is run again
    // whole; its new columns stay the new rows' (the matrix stays symmetric).
    float* full = work.full_row.data();
    rerun_paths_.run(s, full);
    for (Eigen::Index v = 0; v < n_old; ++v) {
      outcome.changed += full[v] != row[v];
      row[v] = full[v];
    }
    outcome.lost = static_cast<Eigen::Index>(lost.size());
    return outcome;
  }
  outcome.lost = static_cast<Eigen::Index>(lost.size());
  for (const Eigen::Index v : lost) d.set(v, std::numeric_limits<double>::infinity());
  // Affected vertices restart from their unaffected neighbours; then every improvement from
  // the new vertices and the shortened edges propagates.
  for (const Eigen::Index v : lost) {
    for (auto f = graph.row_offsets[static_cast<size_t>(v)]; f < graph.row_offsets[static_cast<size_t>(v) + 1]; ++f) {
      const Eigen::Index u = graph.columns[static_cast<size_t>(f)];
      if (!d.affected(u)) d.offer(v, d.value(u) + graph.weights[static_cast<size_t>(f)], 0.0);
    }
  }
  for (const ChangedEdge& e : changes_.crossing) d.offer(e.b, d.value(e.a) + e.weight, 0.0);
  for (const ChangedEdge& e : changes_.lowered) {
    d.offer(e.b, d.value(e.a) + e.weight, 0.0);
    d.offer(e.a, d.value(e.b) + e.weight, 0.0);
  }
  d.settle(graph, 0, n_old, kMargin);
  outcome.changed = d.finish();
  return outcome;
}

}  // namespace mv::internal
