#include "engine/vocab/regimes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mv {

std::string RegimeOptions::Validate() const {
  if (std::string why = embedding.Validate(); !why.empty()) return "embedding." + why;
  if (!(min_angle_spread_deg >= 0.0))
    return "min_angle_spread_deg = " + std::to_string(min_angle_spread_deg) + "; violated: min_angle_spread_deg >= 0";
  if (context_segments < 0)
    return "context_segments = " + std::to_string(context_segments) + "; violated: context_segments >= 0";
  if (min_behaviors < 2) return "min_behaviors = " + std::to_string(min_behaviors) + "; violated: min_behaviors >= 2";
  if (max_behaviors < min_behaviors) {
    return "max_behaviors = " + std::to_string(max_behaviors) + "; violated: max_behaviors >= min_behaviors";
  }
  if (silhouette_sample < 2)
    return "silhouette_sample = " + std::to_string(silhouette_sample) + "; violated: silhouette_sample >= 2";
  if (std::string why = k_means.Validate(); !why.empty()) return "k_means." + why;
  return {};
}

Eigen::MatrixXd standardized_columns(const Eigen::MatrixXd& x, const std::vector<std::uint8_t>& is_angle,
                                     double min_angle_spread_deg) {
  if (static_cast<Eigen::Index>(is_angle.size()) != x.cols()) {
    throw std::invalid_argument("standardized_columns: " + std::to_string(is_angle.size()) + " column kinds for " +
                                std::to_string(x.cols()) + " columns");
  }
  const Eigen::RowVectorXd mean = x.colwise().mean();
  std::vector<Eigen::Index> kept;
  std::vector<double> spread;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const double sd = std::sqrt((x.col(c).array() - mean[c]).square().mean());
    // Constant up to rounding carries nothing, and dividing would amplify the rounding.
    const bool constant = !(sd > 1e-9 * (1.0 + std::abs(mean[c])));
    const bool still = is_angle[static_cast<std::size_t>(c)] != 0 && sd < min_angle_spread_deg;
    if (constant || still) continue;
    kept.push_back(c);
    spread.push_back(sd);
  }
  Eigen::MatrixXd z =
      Eigen::MatrixXd::Zero(x.rows(), std::max<Eigen::Index>(1, static_cast<Eigen::Index>(kept.size())));
  for (std::size_t k = 0; k < kept.size(); ++k) {
    z.col(static_cast<Eigen::Index>(k)) = (x.col(kept[k]).array() - mean[kept[k]]) / spread[k];
  }
  return z;
}

Eigen::MatrixXd temporal_context(const Eigen::MatrixXd& points, const std::vector<int>& stream_of,
                                 int context_segments) {
  const Eigen::Index n = points.rows();
  if (static_cast<Eigen::Index>(stream_of.size()) != n)
    throw std::invalid_argument("temporal_context: one stream per row");
  Eigen::MatrixXd out(n, points.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(points.cols());
    int count = 0;
    for (Eigen::Index j = std::max<Eigen::Index>(0, i - context_segments); j <= std::min(n - 1, i + context_segments);
         ++j) {
      if (stream_of[static_cast<std::size_t>(j)] != stream_of[static_cast<std::size_t>(i)]) continue;
      sum += points.row(j);
      ++count;
    }
    out.row(i) = sum / count;
  }
  return out;
}

namespace {

Clustering as_clustering(const std::vector<int>& label, int count, const Eigen::MatrixXd& points) {
  Clustering c = clustering_of_labels(label, count);
  c.embedding_scale = embedding_rms_radius(points);
  return c;
}

}  // namespace

RegimeChoice choose_regimes(const Eigen::MatrixXd& points, const RegimeOptions& options) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument("RegimeOptions: " + why);
  const Eigen::Index n = points.rows();
  RegimeChoice choice;
  const int most = static_cast<int>(std::min<Eigen::Index>(options.max_behaviors, n - 1));
  const bool coincide = n == 0 || points.cols() == 0 || (points.rowwise() - points.row(0)).cwiseAbs().maxCoeff() == 0.0;
  if (n < 3 || coincide || most < options.min_behaviors) {
    choice.clustering = as_clustering(std::vector<int>(static_cast<std::size_t>(n), 0), n > 0 ? 1 : 0, points);
    return choice;
  }
  std::vector<int> sample;
  if (n > options.silhouette_sample) {
    for (int s = 0; s < options.silhouette_sample; ++s) {
      sample.push_back(static_cast<int>(static_cast<Eigen::Index>(s) * n / options.silhouette_sample));
    }
  }
  double best = -2.0;
  for (int k = options.min_behaviors; k <= most; ++k) {
    KMeansResult run = k_means(points, k, options.k_means);
    const int found = static_cast<int>(run.centres.rows());  // fewer when points repeat
    const double s = found >= 2 ? mean_silhouette(points, run.label, sample) : -1.0;
    choice.counts_tried.push_back(k);
    choice.silhouettes.push_back(s);
    if (s > best) {
      best = s;
      choice.clustering = as_clustering(run.label, found, points);
    }
  }
  return choice;
}

}  // namespace mv
