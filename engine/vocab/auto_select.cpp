#include "engine/vocab/auto_select.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/cluster/sweep_and_prune.hpp"
#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/st_isomap.hpp"

namespace mv {

std::string AutoSelectOptions::Validate() const {
  if (k_candidates.empty()) return "k_candidates is empty";
  for (size_t i = 0; i < k_candidates.size(); ++i) {
    if (k_candidates[i] < 1 || (i > 0 && k_candidates[i] <= k_candidates[i - 1])) {
      return "k_candidates: expected increasing values >= 1";
    }
  }
  if (max_dims < 1) return "max_dims = " + std::to_string(max_dims) + "; violated: max_dims >= 1";
  if (!(elbow_drop >= 0 && elbow_drop < 1)) return "elbow_drop: violated: 0 <= elbow_drop < 1";
  if (!(min_separation > 0 && max_separation > min_separation)) {
    return "separations: violated: 0 < min_separation < max_separation";
  }
  if (separation_steps < 2) return "separation_steps: violated: separation_steps >= 2";
  if (!(geodesic_stability > -1 && geodesic_stability <= 1)) return "geodesic_stability: violated: -1 < value <= 1";
  if (stability_sources < 1) return "stability_sources: violated: stability_sources >= 1";
  return "";
}

std::pair<int, int> widest_plateau(const std::vector<int>& counts, int all) {
  std::pair<int, int> best{-1, -1};
  for (size_t first = 0; first < counts.size();) {
    size_t last = first;
    while (last + 1 < counts.size() && counts[last + 1] == counts[first]) ++last;
    const bool informative = counts[first] != 1 && counts[first] != all;
    if (informative && (best.first < 0 || last - first > static_cast<size_t>(best.second - best.first))) {
      best = {static_cast<int>(first), static_cast<int>(last)};
    }
    first = last + 1;
  }
  return best;
}

namespace {

/// Pearson correlation of two equally sized matrices' entries.
double correlation(const GeodesicMatrix& a, const GeodesicMatrix& b) {
  const Eigen::ArrayXd x = Eigen::Map<const Eigen::ArrayXf>(a.data(), a.size()).cast<double>();
  const Eigen::ArrayXd y = Eigen::Map<const Eigen::ArrayXf>(b.data(), b.size()).cast<double>();
  const Eigen::ArrayXd dx = x - x.mean();
  const Eigen::ArrayXd dy = y - y.mean();
  const double denominator = std::sqrt((dx * dx).sum() * (dy * dy).sum());
  return denominator > 0 ? (dx * dy).sum() / denominator : 1.0;
}

/// Chooses `pass` and `clustering`'s k, dims and relative separation for `points`; returns
/// the evidence and, in `embedding`, the chosen embedding.
PassSelection select_pass(const PointMatrix& points, const std::vector<Eigen::Index>& starts, StIsomapOptions& pass,
                          SweepAndPruneOptions& clustering, const AutoSelectOptions& o, Eigen::MatrixXd& embedding) {
  PassSelection s;
  const Eigen::Index n = points.rows();
  if (n < 4) throw std::invalid_argument("auto selection needs at least 4 segments; got " + std::to_string(n));
  if (pass.mode != EmbeddingMode::pca && pass.neighborhood == NeighborhoodType::k_nearest) {
    // Geodesic rows of a fixed set of sources, at every candidate k.
    std::vector<Eigen::Index> sources;
    const Eigen::Index step = std::max<Eigen::Index>(1, n / std::max(1, o.stability_sources));
    for (Eigen::Index i = 0; i < n; i += step) sources.push_back(i);
    std::vector<GeodesicMatrix> rows;
    for (const int k : o.k_candidates) {
      if (k > n - 2) break;
      StIsomapOptions t = pass;
      t.k = k;
      t.join_components = false;
      StIsomapResult step1;
      const NeighborhoodGraph graph = st_isomap_graph(points, starts, t, step1);
      s.k.push_back(k);
      s.components.push_back(static_cast<int>(step1.graph_components.count()));
      rows.push_back(s.components.back() == 1 ? geodesic_rows(graph, sources) : GeodesicMatrix());
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (size_t i = 0; i < s.k.size(); ++i) {
      s.geodesic_correlation.push_back(i + 1 < s.k.size() && rows[i].size() > 0 && rows[i + 1].size() > 0
                                           ? correlation(rows[i], rows[i + 1])
                                           : nan);
    }
    // The smallest connected and stable k; else the smallest connected; else the largest
    // tried, its components joined (as the base does).
    const auto connected = [&](size_t i) { return s.components[i] == 1; };
    const auto stable = [&](size_t i) { return connected(i) && s.geodesic_correlation[i] >= o.geodesic_stability; };
    const auto first = [&](auto rule) {
      for (size_t i = 0; i < s.k.size(); ++i) {
        if (rule(i)) return static_cast<int>(i);
      }
      return -1;
    };
    int at = first(stable);
    if (at < 0) at = first(connected);
    s.chosen_k = at >= 0 ? s.k[static_cast<size_t>(at)] : (s.k.empty() ? pass.k : s.k.back());
    pass.k = s.chosen_k;
  }
  StIsomapOptions t = pass;
  t.dims = static_cast<int>(std::min<Eigen::Index>(o.max_dims, n - 2));
  t.residual_variance = true;
  const StIsomapResult r = st_isomap(points, starts, t);
  if (r.summary.status != StIsomapStatus::ok) throw std::runtime_error("auto selection: " + r.summary.message);
  s.residual_variance = r.residual_variance;
  int d = 1;
  while (d < s.residual_variance.size() && s.residual_variance[d - 1] - s.residual_variance[d] >= o.elbow_drop) ++d;
  s.chosen_dims = d;
  pass.dims = d;
  embedding = r.embedding.leftCols(d);

  for (int i = 0; i < o.separation_steps; ++i) {
    const double u = static_cast<double>(i) / (o.separation_steps - 1);
    const double sep = o.min_separation * std::pow(o.max_separation / o.min_separation, u);
    SweepAndPruneOptions c = clustering;
    c.relative_separation = sep;
    s.separations.push_back(sep);
    s.clusters.push_back(cluster_sweep_and_prune(embedding, c).cluster_count);
  }
  const auto [first, last] = widest_plateau(s.clusters, static_cast<int>(n));
  s.plateau_first = first;
  s.plateau_last = last;
  if (first >= 0) {
    clustering.relative_separation = std::sqrt(s.separations[static_cast<size_t>(first)] * s.separations[static_cast<size_t>(last)]);
  }
  s.chosen_separation = clustering.relative_separation;
  return s;
}

}  // namespace

AutoSelection select_parameters(const SegmentSet& segments, const VocabularyOptions& base) {
  if (const std::string why = base.auto_options.Validate(); !why.empty()) throw std::invalid_argument("auto_options." + why);
  AutoSelection out;
  out.options = base;
  out.options.auto_select = false;
  const std::vector<Eigen::Index> starts = sequence_starts(segments.stream_of);
  Eigen::MatrixXd first;
  out.evidence.primitives = select_pass(segments.vectors.cast<double>(), starts, out.options.primitive_embedding,
                                        out.options.primitive_clustering, base.auto_options, first);
  Eigen::MatrixXd second;
  out.evidence.behaviors = select_pass(PointMatrix(first), starts, out.options.behavior_embedding,
                                       out.options.behavior_clustering, base.auto_options, second);
  return out;
}

}  // namespace mv
