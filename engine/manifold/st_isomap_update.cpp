#include "engine/manifold/st_isomap_update.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "engine/numeric/stopwatch.hpp"
#include "engine/manifold/blockwise_geodesics.hpp"
#include "engine/manifold/incremental.hpp"
#include "engine/manifold/internal/finish_from_store.hpp"

namespace mv {

namespace {

void check_mode(const StIsomapOptions& options, const char* who) {
  if (options.mode == EmbeddingMode::pca) throw std::invalid_argument(std::string(who) + ": mode pca has no geodesics");
}

StIsomapResult disconnected(StIsomapResult result, const std::string& message) {
  result.summary.status = StIsomapStatus::disconnected_graph;
  result.summary.message = message;
  return result;
}

}  // namespace

StIsomapResult st_isomap_keeping(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                 const StIsomapOptions& options, GeodesicStore& geodesics,
                                 NeighborhoodGraph* graph_out) {
  check_mode(options, "st_isomap_keeping");
  const auto t0 = std::chrono::steady_clock::now();
  StIsomapResult result;
  const Eigen::Index n = points.rows();
  if (geodesics.points() != n) {
    throw std::invalid_argument("st_isomap_keeping: a store of " + std::to_string(geodesics.points()) + " points for " +
                                std::to_string(n) + " points");
  }
  const NeighborhoodGraph graph = st_isomap_graph(std::move(points), sequence_starts, options, result);
  result.summary.geodesic_method = GeodesicMethod::blockwise;
  auto phase = std::chrono::steady_clock::now();
  GeodesicOptions geodesic_options;
  geodesic_options.source_block = options.geodesic_block;
  const BlockwiseGeodesicResult paths = blockwise_geodesic_distances(graph, geodesics, geodesic_options);
  result.summary.times.geodesics_s = seconds_since(phase);
  if (paths.status != GeodesicStatus::ok) return disconnected(std::move(result), paths.message);
  internal::finish_from_store(geodesics, options, result);
  if (graph_out != nullptr) *graph_out = graph;
  result.summary.times.total_s = seconds_since(t0);
  return result;
}

namespace {

/// st_isomap_update's body for either form: `update` runs the incremental geodesics of the
/// new graph from the old one into `geodesics`, and the eigensolve starts from the prior's
/// embedding over what they left there.
template <class Update>
StIsomapResult update_from_prior(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                 const StIsomapOptions& options, const StIsomapPrior& prior, Eigen::Index n_old,
                                 const GeodesicStore& geodesics, NeighborhoodGraph* graph_out, const Update& update) {
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Index n = points.rows();
  // The prior's input: the same rows and sequences, so the same graph its run built.
  std::vector<Eigen::Index> old_starts;
  bool break_at_old_end = n_old == n;
  for (const Eigen::Index s : sequence_starts) {
    if (s < n_old) old_starts.push_back(s);
    break_at_old_end = break_at_old_end || s == n_old;
  }
  if (!break_at_old_end) {
    throw std::invalid_argument("st_isomap_update: a sequence runs across point " + std::to_string(n_old) +
                                ", the end of the prior's input; appended points must start new sequences");
  }
  if (prior.graph != nullptr && prior.graph->vertex_count() != n_old) {
    throw std::invalid_argument("st_isomap_update: the prior's graph has " +
                                std::to_string(prior.graph->vertex_count()) + " vertices, its geodesics " +
                                std::to_string(n_old) + " points");
  }
  NeighborhoodGraph rebuilt;
  if (prior.graph == nullptr) {
    StIsomapResult old_parts;
    rebuilt = st_isomap_graph(points.topRows(n_old), old_starts, options, old_parts);
  }
  const NeighborhoodGraph& old_graph = prior.graph != nullptr ? *prior.graph : rebuilt;
  StIsomapResult result;
  const NeighborhoodGraph graph = st_isomap_graph(std::move(points), sequence_starts, options, result);
  result.summary.geodesic_method = GeodesicMethod::blockwise;
  result.summary.prior_points = n_old;
  auto phase = std::chrono::steady_clock::now();
  GeodesicOptions geodesic_options;
  geodesic_options.source_block = options.geodesic_block;
  const IncrementalGeodesicResult paths = update(old_graph, graph, geodesic_options);
  result.summary.times.geodesics_s = seconds_since(phase);
  if (paths.status != GeodesicStatus::ok) return disconnected(std::move(result), paths.message);
  result.summary.prior_geodesics_recomputed = paths.recomputed_all;
  internal::finish_from_store(geodesics, options, result, &prior.embedding);
  if (graph_out != nullptr) *graph_out = graph;
  result.summary.times.total_s = seconds_since(t0);
  return result;
}

void check_prior(const StIsomapOptions& options, const StIsomapPrior& prior, Eigen::Index n_old, Eigen::Index n) {
  if (n_old < 1 || n_old > n || prior.embedding.rows() != n_old || prior.embedding.cols() != options.dims) {
    throw std::invalid_argument("st_isomap_update: a prior of " + std::to_string(n_old) + " points (embedding " +
                                std::to_string(prior.embedding.rows()) + " x " +
                                std::to_string(prior.embedding.cols()) + "), " + std::to_string(n) +
                                " points now and " + std::to_string(options.dims) +
                                " dimensions; expected the prior's input to be the first rows of this one");
  }
}

}  // namespace

StIsomapResult st_isomap_update(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                const StIsomapOptions& options, const StIsomapPrior& prior, GeodesicStore& geodesics,
                                NeighborhoodGraph* graph_out) {
  check_mode(options, "st_isomap_update");
  if (prior.distances == nullptr) throw std::invalid_argument("st_isomap_update: the prior has no geodesics");
  const Eigen::Index n_old = prior.distances->points();
  check_prior(options, prior, n_old, points.rows());
  if (geodesics.points() != points.rows()) {
    throw std::invalid_argument("st_isomap_update: a store of " + std::to_string(geodesics.points()) + " points for " +
                                std::to_string(points.rows()) + " points");
  }
  return update_from_prior(
      std::move(points), sequence_starts, options, prior, n_old, geodesics, graph_out,
      [&](const NeighborhoodGraph& old_graph, const NeighborhoodGraph& graph, const GeodesicOptions& o) {
        return incremental_geodesic_distances(old_graph, *prior.distances, graph, geodesics, o);
      });
}

StIsomapResult st_isomap_update(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                const StIsomapOptions& options, const StIsomapPrior& prior,
                                AppendedGeodesicStore& geodesics, NeighborhoodGraph* graph_out) {
  check_mode(options, "st_isomap_update");
  if (prior.distances != nullptr && prior.distances != &geodesics) {
    throw std::invalid_argument("st_isomap_update: in place, the prior's geodesics are the store's own");
  }
  const Eigen::Index n_old = geodesics.old_points();
  check_prior(options, prior, n_old, points.rows());  // the store grows by the update
  return update_from_prior(
      std::move(points), sequence_starts, options, prior, n_old, geodesics, graph_out,
      [&](const NeighborhoodGraph& old_graph, const NeighborhoodGraph& graph, const GeodesicOptions& o) {
        return update_geodesics_in_place(old_graph, graph, geodesics, o);
      });
}

}  // namespace mv
