#include "engine/vocab/classify.hpp"

#include <limits>
#include <utility>
#include <stdexcept>
#include <string>

namespace mv {

EmbeddingExtension primitive_extension(const SegmentSet& segments, const Eigen::MatrixXd& embedding1,
                                       const VocabularyOptions& options) {
  const Eigen::Index n = segments.vectors.rows();
  if (embedding1.rows() != n) {
    throw std::invalid_argument("primitive_extension: an embedding of " + std::to_string(embedding1.rows()) +
                                " segments for " + std::to_string(n) + " segments");
  }
  const StIsomapOptions& first = options.primitive_embedding;
  if (first.metric != DistanceMetric::euclidean || first.mode == EmbeddingMode::pca) {
    throw std::invalid_argument(
        "primitive_extension: the primitive embedding must be Isomap with the euclidean metric");
  }
  const std::vector<Eigen::Index> starts = sequence_starts(segments.stream_of);
  PointMatrix points = segments.vectors.cast<double>();
  StIsomapResult scratch;
  NeighborhoodGraph graph = st_isomap_graph(points, starts, first, scratch);
  return EmbeddingExtension(std::move(points), SequenceLayout(n, starts), std::move(graph), embedding1);
}

std::vector<PrimitiveAssignment> classify_segments(const EmbeddingExtension& extension,
                                                   const std::vector<int>& primitive_of, int primitive_count,
                                                   const PointMatrix& segments, const ExtensionOptions& options) {
  const Eigen::MatrixXd& y = extension.embedding();
  if (static_cast<Eigen::Index>(primitive_of.size()) != y.rows()) {
    throw std::invalid_argument("classify_segments: " + std::to_string(primitive_of.size()) + " labels for " +
                                std::to_string(y.rows()) + " embedded segments");
  }
  for (const int p : primitive_of) {
    if (p < 0 || p >= primitive_count) {
      throw std::invalid_argument("classify_segments: primitive " + std::to_string(p) + " outside [0, " +
                                  std::to_string(primitive_count) + ")");
    }
  }
  std::vector<PrimitiveAssignment> out;
  for (PlacedPoint& placement : extension.place(segments, options)) {
    std::vector<double> nearest(static_cast<size_t>(primitive_count), std::numeric_limits<double>::infinity());
    for (Eigen::Index i = 0; i < y.rows(); ++i) {
      double& d = nearest[static_cast<size_t>(primitive_of[static_cast<size_t>(i)])];
      d = std::min(d, (y.row(i) - placement.coordinates).norm());
    }
    PrimitiveAssignment a;
    for (int p = 0; p < primitive_count; ++p) {
      const double d = nearest[static_cast<size_t>(p)];
      if (a.primitive < 0 || d < a.distance) {
        a.runner_up = a.primitive;
        a.runner_up_distance = a.distance;
        a.primitive = p;
        a.distance = d;
      } else if (a.runner_up < 0 || d < a.runner_up_distance) {
        a.runner_up = p;
        a.runner_up_distance = d;
      }
    }
    if (a.runner_up < 0) {
      a.confidence = 1.0;
    } else {
      a.confidence = a.runner_up_distance > 0.0 ? 1.0 - a.distance / a.runner_up_distance : 0.0;
    }
    a.placement = std::move(placement);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace mv
