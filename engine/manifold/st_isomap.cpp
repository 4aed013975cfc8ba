#include "engine/manifold/st_isomap.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "engine/numeric/finite.hpp"
#include "engine/manifold/internal/finish_from_store.hpp"
#include "engine/manifold/internal/format.hpp"
#include "engine/manifold/neighborhood_graph.hpp"
#include "engine/manifold/pca.hpp"
#include "engine/manifold/residual_variance.hpp"
#include "engine/manifold/sequences.hpp"
#include "engine/manifold/blockwise_geodesics.hpp"
#include "engine/manifold/streamed_mds.hpp"
#include "engine/manifold/warm_mds.hpp"
#include <memory>

namespace mv {

namespace {

using internal::format_number;

class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  double lap() {
    const double s = seconds();
    start_ = std::chrono::steady_clock::now();
    return s;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

std::string_view to_string(EmbeddingMode mode) {
  switch (mode) {
    case EmbeddingMode::spatial:
      return "spatial";
    case EmbeddingMode::st:
      return "st";
    case EmbeddingMode::pca:
      return "pca";
  }
  return "unknown";
}

std::optional<EmbeddingMode> embedding_mode_from_string(std::string_view text) {
  if (text == "spatial") return EmbeddingMode::spatial;
  if (text == "st") return EmbeddingMode::st;
  if (text == "pca") return EmbeddingMode::pca;
  return std::nullopt;
}

std::string_view to_string(GeodesicMethod method) {
  switch (method) {
    case GeodesicMethod::automatic:
      return "auto";
    case GeodesicMethod::exact:
      return "exact";
    case GeodesicMethod::blockwise:
      return "blockwise";
    case GeodesicMethod::landmark:
      return "landmark";
  }
  return "unknown";
}

std::optional<GeodesicMethod> geodesic_method_from_string(std::string_view text) {
  if (text == "auto") return GeodesicMethod::automatic;
  if (text == "exact") return GeodesicMethod::exact;
  if (text == "blockwise") return GeodesicMethod::blockwise;
  if (text == "landmark") return GeodesicMethod::landmark;
  return std::nullopt;
}

GeodesicMethod StIsomapOptions::method_for(Eigen::Index points) const {
  if (geodesic_method != GeodesicMethod::automatic) return geodesic_method;
  if (points <= exact_max_points) return GeodesicMethod::exact;
  if (points <= blockwise_max_points) return GeodesicMethod::blockwise;
  return GeodesicMethod::landmark;
}

std::string_view to_string(StIsomapStatus status) {
  switch (status) {
    case StIsomapStatus::not_run:
      return "not_run";
    case StIsomapStatus::ok:
      return "ok";
    case StIsomapStatus::disconnected_graph:
      return "disconnected_graph";
    case StIsomapStatus::eigensolver_failed:
      return "eigensolver_failed";
  }
  return "unknown";
}

NeighborhoodOptions StIsomapOptions::neighborhood_options() const {
  NeighborhoodOptions o;
  o.type = neighborhood;
  o.k = k;
  o.epsilon = epsilon;
  o.trivial_window = trivial_window;
  return o;
}

TemporalNeighborOptions StIsomapOptions::temporal_options() const {
  TemporalNeighborOptions o;
  o.c_atn = c_atn;
  o.c_ctn = c_ctn;
  return o;
}

MdsOptions StIsomapOptions::mds_options() const {
  MdsOptions o;
  o.dims = dims;
  o.lanczos_vectors = lanczos_vectors;
  o.max_restarts = max_restarts;
  o.tolerance = eigen_tolerance;
  return o;
}

std::string StIsomapOptions::Validate() const {
  if (dims < 1) return "dims = " + std::to_string(dims) + "; violated: dims >= 1";
  if (mode == EmbeddingMode::pca) return "";
  if (std::string why = neighborhood_options().Validate(); !why.empty()) return why;
  if (mode == EmbeddingMode::st) {
    if (std::string why = temporal_options().Validate(); !why.empty()) return why;
  }
  if (metric == DistanceMetric::phase_space && !(velocity_weight > 0.0 && std::isfinite(velocity_weight))) {
    return "velocity_weight = " + format_number(velocity_weight) + "; violated: 0 < velocity_weight < inf";
  }
  if (geodesic_block < 1)
    return "geodesic_block = " + std::to_string(geodesic_block) + "; violated: geodesic_block >= 1";
  if (exact_max_points < 0 || blockwise_max_points < exact_max_points) {
    return "blockwise_max_points = " + std::to_string(blockwise_max_points) +
           "; violated: 0 <= exact_max_points <= blockwise_max_points";
  }
  if (std::string why = landmark.Validate(); !why.empty()) return "landmark." + why;
  return mds_options().Validate();
}

std::string StIsomapSummary::BriefReport() const {
  std::string line = "st_isomap " + std::string(to_string(mode)) + ": " + std::string(to_string(status));
  if (!message.empty()) line += " (" + message + ")";
  line += ", " + std::to_string(points) + " points";
  if (graph_edges >= 0) line += ", " + std::to_string(graph_edges) + " graph edges";
  if (ctn_pairs >= 0) {
    line += ", " + std::to_string(ctn_pairs) + " CTN pairs in " + std::to_string(ctn_components) + " components";
  }
  if (eigensolver.matrix_vector_products >= 0) {
    line += ", " + std::to_string(eigensolver.matrix_vector_products) + " products";
  }
  line += ", " + format_number(std::round(times.total_s * 1000.0) / 1000.0) + " s";
  return line;
}

namespace {

/// Step 1: phase space, neighbourhoods, temporal neighbours, graph, joining links.
NeighborhoodGraph internal_graph(PointMatrix points, const SequenceLayout& layout, const StIsomapOptions& options,
                                 StIsomapResult& result, Stopwatch& phase) {
  StIsomapSummary& summary = result.summary;
  if (options.metric == DistanceMetric::phase_space) {
    points = phase_space_points(points, layout, options.velocity_weight);
  }
  const Neighborhoods neighborhoods = find_neighborhoods(points, layout, options.neighborhood_options());
  summary.spatial_neighbors = neighborhoods.entry_count();
  summary.times.neighbors_s = phase.lap();

  GraphEdges edges;
  if (options.mode == EmbeddingMode::st) {
    const TemporalNeighborOptions temporal = options.temporal_options();
    edges.temporal = weighted_temporal_edges(points, layout, temporal);
    result.ctn_pairs = common_temporal_neighbors(neighborhoods, layout);
    edges.common = common_temporal_edges(neighborhoods, result.ctn_pairs, temporal);
    result.ctn_components = link_components(points.rows(), result.ctn_pairs);
    summary.wtn_edges = static_cast<Eigen::Index>(edges.temporal.size());
    summary.ctn_pairs = static_cast<Eigen::Index>(result.ctn_pairs.size());
    summary.ctn_components = result.ctn_components.non_singleton_count();
    summary.times.temporal_neighbors_s = phase.lap();
  }
  edges.spatial = spatial_edges(neighborhoods);
  NeighborhoodGraph graph = build_neighborhood_graph(points.rows(), edges);
  result.graph_components = graph_components(graph);
  summary.graph_components = result.graph_components.count();
  summary.joining_links = 0;
  if (result.graph_components.count() > 1 && options.join_components) {
    const std::vector<PointLink> links =
        shortest_component_links(points, result.graph_components.component_of, result.graph_components.count());
    graph = add_links(graph, links);
    summary.joining_links = static_cast<Eigen::Index>(links.size());
  }
  summary.graph_edges = graph.edge_count();
  summary.times.graph_s = phase.lap();

  return graph;  // `points` is released here, before the N×N matrix
}

void finish_eigensolve(const MdsResult& mds, StIsomapResult& result) {
  StIsomapSummary& summary = result.summary;
  summary.eigensolver = mds.summary;
  result.embedding = mds.embedding;
  result.eigenvalues = mds.eigenvalues;
  if (mds.summary.status != EigenSolverStatus::converged) {
    summary.status = StIsomapStatus::eigensolver_failed;
    summary.message = mds.summary.message;
  }
}

StIsomapResult finish_blockwise(const NeighborhoodGraph& graph, const StIsomapOptions& options, StIsomapResult& result,
                                Stopwatch& total, Stopwatch& phase) {
  StIsomapSummary& summary = result.summary;
  std::unique_ptr<GeodesicStore> store = options.geodesic_store
                                             ? options.geodesic_store(graph.vertex_count())
                                             : std::make_unique<MemoryGeodesicStore>(graph.vertex_count());
  GeodesicOptions geodesic_options;
  geodesic_options.source_block = options.geodesic_block;
  const BlockwiseGeodesicResult geodesics = blockwise_geodesic_distances(graph, *store, geodesic_options);
  summary.times.geodesics_s = phase.lap();
  if (geodesics.status != GeodesicStatus::ok) {
    summary.status = StIsomapStatus::disconnected_graph;
    summary.message = geodesics.message;
    summary.times.total_s = total.seconds();
    return std::move(result);
  }
  internal::finish_from_store(*store, options, result);
  summary.times.total_s = total.seconds();
  return std::move(result);
}

StIsomapResult finish_landmark(const NeighborhoodGraph& graph, const StIsomapOptions& options, StIsomapResult& result,
                               Stopwatch& total, Stopwatch& phase) {
  StIsomapSummary& summary = result.summary;
  if (graph_components(graph).count() > 1) {
    summary.status = StIsomapStatus::disconnected_graph;
    summary.message = "the neighbourhood graph is disconnected; raise k or join the components (join_components)";
    summary.times.total_s = total.seconds();
    return std::move(result);
  }
  LandmarkResult landmark = landmark_isomap(graph, options.landmark, options.mds_options());
  summary.times.geodesics_s = phase.lap();
  summary.landmarks = static_cast<Eigen::Index>(landmark.landmarks.size());
  result.landmarks = landmark.landmarks;
  MdsResult mds;
  mds.embedding = std::move(landmark.embedding);
  mds.eigenvalues = std::move(landmark.eigenvalues);
  mds.summary = landmark.summary;
  finish_eigensolve(mds, result);
  // No N×N matrix exists: the residual variance is not computed (it would need one).
  if (summary.status != StIsomapStatus::eigensolver_failed) {
    summary.status = StIsomapStatus::ok;
    summary.message.clear();
  }
  summary.times.total_s = total.seconds();
  return std::move(result);
}

}  // namespace

void internal::finish_from_store(const GeodesicStore& store, const StIsomapOptions& options, StIsomapResult& result,
                                 const Eigen::MatrixXd* previous_embedding) {
  StIsomapSummary& summary = result.summary;
  Stopwatch phase;
  // The in-memory kernels are the faster ones.
  const auto* memory = dynamic_cast<const MemoryGeodesicStore*>(&store);
  const auto* appended = dynamic_cast<const AppendedGeodesicStore*>(&store);
  const MdsResult mds =
      previous_embedding == nullptr ? streamed_classical_mds(store, options.mds_options())
      : memory != nullptr   ? warm_classical_mds(memory->matrix(), options.mds_options(), *previous_embedding).mds
      : appended != nullptr ? warm_classical_mds(*appended, options.mds_options(), *previous_embedding).mds
                            : warm_streamed_classical_mds(store, options.mds_options(), *previous_embedding).mds;
  summary.times.eigensolve_s = phase.lap();
  finish_eigensolve(mds, result);
  if (summary.status == StIsomapStatus::eigensolver_failed) return;
  if (options.residual_variance) {
    result.residual_variance = streamed_residual_variance(store, result.embedding);
    summary.times.residual_variance_s = phase.lap();
  }
  summary.status = StIsomapStatus::ok;
  summary.message.clear();
}

NeighborhoodGraph st_isomap_graph(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                                  const StIsomapOptions& options, StIsomapResult& result) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("StIsomapOptions: " + why);
  }
  if (options.mode == EmbeddingMode::pca) throw std::invalid_argument("st_isomap_graph: mode pca has no graph");
  const SequenceLayout layout(points.rows(), sequence_starts);
  result.summary.mode = options.mode;
  result.summary.points = points.rows();
  result.summary.input_dims = points.cols();
  result.summary.sequences = layout.sequence_count();
  Stopwatch phase;
  return internal_graph(std::move(points), layout, options, result, phase);
}

StIsomapResult st_isomap(PointMatrix points, const std::vector<Eigen::Index>& sequence_starts,
                         const StIsomapOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("StIsomapOptions: " + why);
  }
  Stopwatch total;
  Stopwatch phase;
  const SequenceLayout layout(points.rows(), sequence_starts);
  StIsomapResult result;
  StIsomapSummary& summary = result.summary;
  summary.mode = options.mode;
  summary.points = points.rows();
  summary.input_dims = points.cols();
  summary.sequences = layout.sequence_count();
  if (const size_t at = numeric::first_non_finite(points.data(), static_cast<size_t>(points.size()));
      at != static_cast<size_t>(points.size())) {
    throw std::invalid_argument("st_isomap: point " + std::to_string(at / static_cast<size_t>(points.cols())) +
                                " has a non-finite coordinate");
  }

  if (options.mode == EmbeddingMode::pca) {
    PcaOptions pca;
    pca.dims = options.dims;
    pca.tolerance = options.eigen_tolerance;
    pca.max_restarts = options.max_restarts;
    PcaResult out = principal_components(points, pca);
    summary.times.eigensolve_s = phase.lap();
    summary.eigensolver = out.summary;
    result.eigenvalues = std::move(out.eigenvalues);
    result.embedding = std::move(out.embedding);
    if (out.summary.status != EigenSolverStatus::converged) {
      summary.status = StIsomapStatus::eigensolver_failed;
      summary.message = out.summary.message;
    } else {
      if (options.residual_variance) {
        result.residual_variance = residual_variance_euclidean(points, result.embedding);
        summary.times.residual_variance_s = phase.lap();
      }
      summary.status = StIsomapStatus::ok;
      summary.message.clear();
    }
    summary.times.total_s = total.seconds();
    return result;
  }

  NeighborhoodGraph graph = internal_graph(std::move(points), layout, options, result, phase);
  summary.geodesic_method = options.method_for(summary.points);
  if (summary.geodesic_method == GeodesicMethod::blockwise)
    return finish_blockwise(graph, options, result, total, phase);
  if (summary.geodesic_method == GeodesicMethod::landmark) return finish_landmark(graph, options, result, total, phase);

  GeodesicOptions geodesic_options;
  geodesic_options.source_block = options.geodesic_block;
  GeodesicResult geodesics = geodesic_distances(graph, geodesic_options);
  summary.times.geodesics_s = phase.lap();
  if (geodesics.status != GeodesicStatus::ok) {
    summary.status = StIsomapStatus::disconnected_graph;
    summary.message = geodesics.message;
    summary.times.total_s = total.seconds();
    return result;
  }

  MdsResult mds = classical_mds(geodesics.distances, options.mds_options());
  summary.times.eigensolve_s = phase.lap();
  summary.eigensolver = mds.summary;
  result.embedding = std::move(mds.embedding);
  result.eigenvalues = std::move(mds.eigenvalues);
  if (mds.summary.status != EigenSolverStatus::converged) {
    summary.status = StIsomapStatus::eigensolver_failed;
    summary.message = mds.summary.message;
    summary.times.total_s = total.seconds();
    return result;
  }
  if (options.residual_variance) {
    result.residual_variance = residual_variance(geodesics.distances, result.embedding);
    summary.times.residual_variance_s = phase.lap();
  }
  summary.status = StIsomapStatus::ok;
  summary.message.clear();
  summary.times.total_s = total.seconds();
  return result;
}

}  // namespace mv
