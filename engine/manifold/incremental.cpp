#include "engine/manifold/incremental.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/numeric/stopwatch.hpp"
#include "engine/manifold/blockwise_geodesics.hpp"
#include "engine/manifold/internal/old_row_update.hpp"
#include "engine/parallel/parallel_for.hpp"

namespace mv {

namespace {

void check_arguments(const NeighborhoodGraph& old_graph, Eigen::Index old_points, const NeighborhoodGraph& new_graph,
                     const GeodesicOptions& options, double rerun_fraction, double recompute_fraction) {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("GeodesicOptions: " + why);
  if (!(rerun_fraction >= 0) || !(recompute_fraction >= 0)) {
    throw std::invalid_argument("incremental geodesics: rerun_fraction = " + std::to_string(rerun_fraction) +
                                ", recompute_fraction = " + std::to_string(recompute_fraction) +
                                "; violated: rerun_fraction >= 0, recompute_fraction >= 0");
  }
  const Eigen::Index n_old = old_graph.vertex_count(), n = new_graph.vertex_count();
  if (n < n_old || old_points != n_old) {
    throw std::invalid_argument("incremental geodesics: old graph " + std::to_string(n_old) + ", old distances " +
                                std::to_string(old_points) + ", new graph " + std::to_string(n) +
                                " points; expected new >= old and distances of the old graph");
  }
}

/// What both drivers share: the graph changes, the new rows (symmetrised among themselves),
/// and the per-row step over a range of old sources with its counters.
class Update {
 public:
  Update(const NeighborhoodGraph& old_graph, const NeighborhoodGraph& new_graph, double rerun_fraction,
         IncrementalGeodesicResult& result)
      : n_old_(old_graph.vertex_count()),
        n_(new_graph.vertex_count()),
        changes_(internal::graph_changes(old_graph, new_graph)),
        step_(old_graph, new_graph, changes_, rerun_fraction * static_cast<double>(n_old_)),
        workspaces_([n = n_] { return internal::OldRowWorkspace(n); }),
        result_(result) {
    result.raised_edges = static_cast<Eigen::Index>(changes_.raised.size());
    result.lowered_edges = static_cast<Eigen::Index>(changes_.lowered.size());
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Eigen::Index> sources(static_cast<size_t>(n_ - n_old_));
    for (size_t x = 0; x < sources.size(); ++x) sources[x] = n_old_ + static_cast<Eigen::Index>(x);
    new_rows_ = geodesic_rows(new_graph, sources);
    const Eigen::Index m = n_ - n_old_;
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = i + 1; j < m; ++j) {
        const float d = std::min(new_rows_(i, n_old_ + j), new_rows_(j, n_old_ + i));
        new_rows_(i, n_old_ + j) = d;
        new_rows_(j, n_old_ + i) = d;
      }
    }
    result.new_sources = m;
    result.new_rows_s = seconds_since(t0);
  }

  GeodesicMatrix& new_rows() { return new_rows_; }
  /// Old source s's distances to the new vertices: column s of the new rows (by symmetry),
  /// read in place rather than transposed into a fresh matrix.
  const float* tail(Eigen::Index s) const { return new_rows_.data() + s; }
  Eigen::Index tail_stride() const { return new_rows_.outerStride(); }

  /// Old sources [begin, begin + count), source begin + r's row at row(r) (N_old entries);
  /// rows already updated by the sample are skipped.
  template <class RowOf>
  void rows(Eigen::Index begin, Eigen::Index count, const RowOf& row) {
    const auto t0 = std::chrono::steady_clock::now();
    mv::parallel_for(Eigen::Index{0}, count, [&](Eigen::Index r) {
      const Eigen::Index s = begin + r;
      if (!sampled_in_place_.empty() && sampled_in_place_[static_cast<size_t>(s)]) return;
      count_outcome(step_.update(s, row(r), tail(s), tail_stride(), workspaces_.local()));
    });
    result_.old_rows_s += seconds_since(t0);
  }

  /// Old rows the sample tries: every 64th, at least 16.
  Eigen::Index sample_size() const { return std::min(n_old_, std::max<Eigen::Index>(16, n_old_ / 64)); }

  /// Whether more than `fraction` of the old rows would run again, judged on sample_size()
  /// of them, sample i being source i·N_old/count. In place, `row(i, s)` is old row s
  /// itself: its update stands (a recompute replaces it anyway) and rows() skips it.
  /// Otherwise `row(i, s)` gives a copy of it (called serially first) and the outcome only
  /// informs the choice.
  template <class RowOf>
  bool most_rows_rerun(double fraction, bool in_place, const RowOf& row) {
    if (!std::isfinite(fraction) || n_old_ == 0) return false;
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::Index count = sample_size();
    std::vector<float*> rows(static_cast<size_t>(count));
    for (Eigen::Index i = 0; i < count; ++i) rows[static_cast<size_t>(i)] = row(i, i * n_old_ / count);
    if (in_place) sampled_in_place_.assign(static_cast<size_t>(n_old_), 0);
    std::atomic<Eigen::Index> reruns{0};
    mv::parallel_for(Eigen::Index{0}, count, [&](Eigen::Index i) {
      const Eigen::Index s = i * n_old_ / count;
      const internal::OldRowOutcome o =
          step_.update(s, rows[static_cast<size_t>(i)], tail(s), tail_stride(), workspaces_.local());
      reruns += o.rerun;
      if (in_place) {
        count_outcome(o);
        sampled_in_place_[static_cast<size_t>(s)] = 1;
      }
    });
    result_.sampled_sources = count;
    result_.sampled_reruns = reruns.load();
    result_.old_rows_s += seconds_since(t0);
    return static_cast<double>(result_.sampled_reruns) > fraction * static_cast<double>(count);
  }

  /// The counts of a recompute: every old row computed afresh.
  void finish_recomputed() {
    result_.recomputed_all = true;
    result_.recomputed_sources = result_.rerun_sources = n_old_;
    result_.updated_sources = 0;
    result_.status = GeodesicStatus::ok;
    result_.message.clear();
  }

  void count_outcome(const internal::OldRowOutcome& o) {
    changed_ += o.changed;
    recomputed_ += o.lost > 0 || o.rerun;
    rerun_ += o.rerun;
    if (!o.rerun) lost_ += o.lost;
  }

  void finish() {
    result_.lost_entries = lost_.load();
    result_.recomputed_sources = recomputed_.load();
    result_.rerun_sources = rerun_.load();
    result_.updated_sources = n_old_ - result_.recomputed_sources;
    result_.shortened_entries = changed_.load();
    result_.status = GeodesicStatus::ok;
    result_.message.clear();
  }

 private:
  Eigen::Index n_old_, n_;
  internal::GraphChanges changes_;
  internal::OldRowUpdate step_;
  tbb::enumerable_thread_specific<internal::OldRowWorkspace> workspaces_;
  IncrementalGeodesicResult& result_;
  GeodesicMatrix new_rows_;
  std::atomic<Eigen::Index> changed_{0}, recomputed_{0}, rerun_{0}, lost_{0};
  std::vector<char> sampled_in_place_;  // per old source: updated by the sample (in place)
};

bool disconnected(const NeighborhoodGraph& new_graph, IncrementalGeodesicResult& result) {
  const Components c = graph_components(new_graph);
  if (c.count() <= 1) return false;
  result.status = GeodesicStatus::disconnected_graph;
  result.message = "the new neighbourhood graph has " + std::to_string(c.count()) + " connected components";
  return true;
}

}  // namespace

IncrementalGeodesicResult incremental_geodesic_distances(const NeighborhoodGraph& old_graph,
                                                         const GeodesicStore& old_distances,
                                                         const NeighborhoodGraph& new_graph, GeodesicStore& out,
                                                         const GeodesicOptions& options, double rerun_fraction,
                                                         double recompute_fraction) {
  check_arguments(old_graph, old_distances.points(), new_graph, options, rerun_fraction, recompute_fraction);
  const Eigen::Index n_old = old_graph.vertex_count(), n = new_graph.vertex_count();
  if (out.points() != n) {
    throw std::invalid_argument("incremental_geodesic_distances: output of " + std::to_string(out.points()) +
                                " points for a new graph of " + std::to_string(n));
  }
  IncrementalGeodesicResult result;
  if (disconnected(new_graph, result)) return result;
  Update update(old_graph, new_graph, rerun_fraction, result);
  GeodesicMatrix copies(update.sample_size(), n_old), one_row(1, n_old);
  if (update.most_rows_rerun(recompute_fraction, false, [&](Eigen::Index i, Eigen::Index s) {
        old_distances.read_block(s, 0, one_row);
        copies.row(i) = one_row;
        return copies.row(i).data();
      })) {
    const auto t0 = std::chrono::steady_clock::now();
    const BlockwiseGeodesicResult full = blockwise_geodesic_distances(new_graph, out, options);
    result.old_rows_s = seconds_since(t0);
    if (full.status != GeodesicStatus::ok) {
      result.status = full.status;
      result.message = full.message;
      return result;
    }
    update.finish_recomputed();
    return result;
  }
  // Block by block: the old rows read into the first N_old columns of full-width rows, updated
  // there, completed with their tails and written.
  const Eigen::Index block = options.source_block;
  GeodesicMatrix old_rows, rows;
  for (Eigen::Index begin = 0; begin < n_old; begin += block) {
    const Eigen::Index count = std::min(block, n_old - begin);
    auto t0 = std::chrono::steady_clock::now();
    old_rows.resize(count, n_old);
    old_distances.read_block(begin, 0, old_rows);
    rows.resize(count, n);
    rows.leftCols(n_old) = old_rows;
    result.store_s += seconds_since(t0);
    update.rows(begin, count, [&](Eigen::Index r) { return rows.row(r).data(); });
    t0 = std::chrono::steady_clock::now();
    rows.middleCols(n_old, n - n_old) = update.new_rows().block(0, begin, n - n_old, count).transpose();
    out.write_rows(begin, rows);
    result.store_s += seconds_since(t0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const GeodesicMatrix& new_rows = update.new_rows();
  for (Eigen::Index begin = 0; begin < n - n_old; begin += block) {
    const Eigen::Index count = std::min(block, n - n_old - begin);
    out.write_rows(n_old + begin, new_rows.middleRows(begin, count));
  }
  result.store_s += seconds_since(t0);
  update.finish();
  return result;
}

IncrementalGeodesicResult update_geodesics_in_place(const NeighborhoodGraph& old_graph,
                                                    const NeighborhoodGraph& new_graph,
                                                    AppendedGeodesicStore& geodesics, const GeodesicOptions& options,
                                                    double rerun_fraction, double recompute_fraction) {
  if (geodesics.points() != geodesics.old_points()) {
    throw std::invalid_argument("update_geodesics_in_place: the store already has " +
                                std::to_string(geodesics.points() - geodesics.old_points()) + " appended rows");
  }
  check_arguments(old_graph, geodesics.old_points(), new_graph, options, rerun_fraction, recompute_fraction);
  IncrementalGeodesicResult result;
  if (disconnected(new_graph, result)) return result;
  Update update(old_graph, new_graph, rerun_fraction, result);
  GeodesicMatrix& old_block = geodesics.old_block();
  if (update.most_rows_rerun(recompute_fraction, true,
                             [&](Eigen::Index, Eigen::Index s) { return old_block.row(s).data(); })) {
    const auto t0 = std::chrono::steady_clock::now();
    old_block = GeodesicMatrix();  // freed first: two N × N would double the peak
    GeodesicResult full = geodesic_distances(new_graph, options);
    result.old_rows_s = seconds_since(t0);
    geodesics = AppendedGeodesicStore(std::move(full.distances));
    update.finish_recomputed();
    return result;
  }
  update.rows(0, old_block.rows(), [&](Eigen::Index r) { return old_block.row(r).data(); });
  geodesics.appended_rows() = std::move(update.new_rows());
  update.finish();
  return result;
}

}  // namespace mv
