#include "engine/manifold/out_of_sample.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/internal/format.hpp"

namespace mv {

namespace {

/// The k nearest embedded points of `x` (exact double distances, ties by index).
std::vector<std::pair<double, Eigen::Index>> nearest_points(const PointMatrix& points,
                                                            const Eigen::Ref<const Eigen::RowVectorXd>& x, int k) {
  std::vector<std::pair<double, Eigen::Index>> all(static_cast<size_t>(points.rows()));
  for (Eigen::Index j = 0; j < points.rows(); ++j) all[static_cast<size_t>(j)] = {(points.row(j) - x).squaredNorm(), j};
  const size_t kept = std::min(all.size(), static_cast<size_t>(k));
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(kept), all.end());
  all.resize(kept);
  for (auto& [d, j] : all) d = std::sqrt(d);
  return all;
}

/// Sequence points placed per pass: bounds the geodesic rows held at once (k per point).
constexpr Eigen::Index kChunk = 64;

}  // namespace

std::string ExtensionOptions::Validate() const {
  if (k < 1) return "k = " + std::to_string(k) + "; violated: k >= 1";
  if (!(c_ctn >= 1.0 && std::isfinite(c_ctn))) {
    return "c_ctn = " + internal::format_number(c_ctn) + "; violated: 1 <= c_ctn < inf";
  }
  return "";
}

EmbeddingExtension::EmbeddingExtension(PointMatrix points, SequenceLayout layout, NeighborhoodGraph graph,
                                       Eigen::MatrixXd embedding)
    : points_(std::move(points)),
      layout_(std::move(layout)),
      graph_(std::move(graph)),
      embedding_(std::move(embedding)) {
  const Eigen::Index n = points_.rows();
  if (graph_.vertex_count() != n || embedding_.rows() != n || layout_.point_count() != n) {
    throw std::invalid_argument("EmbeddingExtension: " + std::to_string(n) + " points but a graph of " +
                                std::to_string(graph_.vertex_count()) + " vertices, an embedding of " +
                                std::to_string(embedding_.rows()) + " rows and a layout of " +
                                std::to_string(layout_.point_count()) + " points");
  }
  if (embedding_.cols() < 1 || n <= embedding_.cols()) {
    throw std::invalid_argument("EmbeddingExtension: an embedding of " + std::to_string(n) + " points in " +
                                std::to_string(embedding_.cols()) + " dimensions cannot be extended");
  }
  mean_squared_ = mean_squared_geodesics(graph_);
  const Eigen::MatrixXd gram = embedding_.transpose() * embedding_;
  const Eigen::LLT<Eigen::MatrixXd> llt(gram);
  if (llt.info() != Eigen::Success || !(gram.diagonal().minCoeff() > 0.0)) {
    throw std::invalid_argument(
        "EmbeddingExtension: the embedding's columns are degenerate (YᵀY is not positive definite)");
  }
  projection_ = 0.5 * llt.solve(embedding_.transpose());
}

std::vector<PlacedPoint> EmbeddingExtension::place(const PointMatrix& sequence, const ExtensionOptions& options) const {
  if (const std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("ExtensionOptions: " + why);
  if (sequence.cols() != points_.cols()) {
    throw std::invalid_argument("EmbeddingExtension::place: points of dimension " + std::to_string(sequence.cols()) +
                                ", the embedded points have " + std::to_string(points_.cols()));
  }
  const Eigen::Index m = sequence.rows();
  const Eigen::Index n = points_.rows();
  std::vector<std::vector<std::pair<double, Eigen::Index>>> neighbors(static_cast<size_t>(m));
  mv::parallel_for(Eigen::Index{0}, m, [&](Eigen::Index t) {
    neighbors[static_cast<size_t>(t)] = nearest_points(points_, sequence.row(t), options.k);
  });
  const auto is_neighbor = [&](Eigen::Index t, Eigen::Index j) {
    for (const auto& [d, i] : neighbors[static_cast<size_t>(t)]) {
      if (i == j) return true;
    }
    return false;
  };

  std::vector<PlacedPoint> placed(static_cast<size_t>(m));
  for (Eigen::Index begin = 0; begin < m; begin += kChunk) {
    const Eigen::Index end = std::min(m, begin + kChunk);
    std::vector<Eigen::Index> sources;
    for (Eigen::Index t = begin; t < end; ++t) {
      for (const auto& [d, j] : neighbors[static_cast<size_t>(t)]) sources.push_back(j);
    }
    std::sort(sources.begin(), sources.end());
    sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
    const GeodesicMatrix rows = geodesic_rows(graph_, sources);
    const auto row_of = [&](Eigen::Index j) {
      return std::lower_bound(sources.begin(), sources.end(), j) - sources.begin();
    };
    mv::parallel_for(begin, end, [&](Eigen::Index t) {
      PlacedPoint& p = placed[static_cast<size_t>(t)];
      const auto& own = neighbors[static_cast<size_t>(t)];
      p.nearest = own.front().second;
      p.nearest_distance = own.front().first;
      Eigen::VectorXd delta = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
      for (const auto& [distance, j] : own) {
        double w = distance;
        if (t + 1 < m && layout_.has_successor(j) && is_neighbor(t + 1, j + 1)) {
          w /= options.c_ctn;
          ++p.ctn_edges;
        }
        const auto row = rows.row(row_of(j));
        for (Eigen::Index i = 0; i < n; ++i) delta[i] = std::min(delta[i], w + static_cast<double>(row[i]));
      }
      p.coordinates = (projection_ * (mean_squared_ - delta.cwiseAbs2())).transpose();
    });
  }
  return placed;
}

}  // namespace mv
