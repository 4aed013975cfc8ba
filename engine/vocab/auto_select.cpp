#include "engine/vocab/auto_select.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "engine/cluster/sweep_and_prune.hpp"
#include "engine/manifold/geodesics.hpp"
#include "engine/eval/clustering_metrics.hpp"
#include "engine/eval/sequence_modularity.hpp"
#include "engine/manifold/neighbors.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "engine/numeric/random.hpp"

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
  if (!(perturbation >= 0)) return "perturbation: violated: perturbation >= 0";
  if (perturbed_copies < 1) return "perturbed_copies: violated: perturbed_copies >= 1";
  if (!(stability_weight >= 0)) return "stability_weight: violated: stability_weight >= 0";
  if (min_behavior_dims < 1 || min_behavior_dims > max_dims) {
    return "min_behavior_dims: violated: 1 <= min_behavior_dims <= max_dims";
  }
  return "";
}

double behavior_score(double modularity, double stability, const AutoSelectOptions& options) {
  // ARI can fall below 0; a clustering less stable than chance counts as not stable at all.
  return modularity * std::pow(std::max(0.0, stability), options.stability_weight);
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

/// Chooses `pass`'s k and dims for `points`; returns the evidence and, in `embedding`, the
/// embedding in every dimension tried (the first chosen_dims columns are the chosen one:
/// MDS coordinates are nested). The separation is chosen afterwards, from both passes.
PassSelection select_embedding(const PointMatrix& points, const std::vector<Eigen::Index>& starts,
                               StIsomapOptions& pass, const AutoSelectOptions& o, Eigen::MatrixXd& embedding) {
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
      s.geodesic_correlation.push_back(
          i + 1 < s.k.size() && rows[i].size() > 0 && rows[i + 1].size() > 0 ? correlation(rows[i], rows[i + 1]) : nan);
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
  // PCA has no more dimensions than its input (the behavior pass's input is the first
  // embedding); Isomap's MDS up to n - 2.
  Eigen::Index most = std::min<Eigen::Index>(o.max_dims, n - 2);
  if (pass.mode == EmbeddingMode::pca) most = std::min(most, points.cols());
  t.dims = static_cast<int>(most);
  t.residual_variance = true;
  const StIsomapResult r = st_isomap(points, starts, t);
  if (r.summary.status != StIsomapStatus::ok) throw std::runtime_error("auto selection: " + r.summary.message);
  s.residual_variance = r.residual_variance;
  const double scale = s.residual_variance.size() > 0 ? s.residual_variance[0] : 0.0;
  int d = 1;
  while (d < s.residual_variance.size() &&
         s.residual_variance[d - 1] - s.residual_variance[d] >= o.elbow_drop * scale) {
    ++d;
  }
  s.chosen_dims = d;
  pass.dims = d;
  embedding = r.embedding;
  return s;
}

Eigen::MatrixXd embed(const PointMatrix& points, const std::vector<Eigen::Index>& starts, const StIsomapOptions& pass) {
  StIsomapResult r = st_isomap(points, starts, pass);
  if (r.summary.status != StIsomapStatus::ok) throw std::runtime_error("auto selection: " + r.summary.message);
  return std::move(r.embedding);
}

/// The behavior embedding of `copies` perturbed copies of the segments (both passes rerun
/// with the chosen options): what sampling noise does to the behavior clusters.
std::vector<Eigen::MatrixXd> perturbed_behavior_embeddings(const PointMatrix& points,
                                                           const std::vector<Eigen::Index>& starts,
                                                           const VocabularyOptions& chosen, int behavior_dims,
                                                           const AutoSelectOptions& o) {
  NeighborhoodOptions nearest_one;
  nearest_one.k = 1;
  const Neighborhoods nearest = find_neighborhoods(points, SequenceLayout(points.rows(), starts), nearest_one);
  std::vector<double> d = nearest.distances;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double sigma = o.perturbation * d[d.size() / 2] / std::sqrt(static_cast<double>(points.cols()));
  StIsomapOptions behavior_pass = chosen.behavior_embedding;
  behavior_pass.dims = behavior_dims;
  std::vector<Eigen::MatrixXd> out;
  for (int c = 0; c < o.perturbed_copies; ++c) {
    std::mt19937_64 rng(derived_seed(o.seed, static_cast<std::uint64_t>(c)));
    PointMatrix q = points;
    for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] += sigma * standard_normal(rng);
    out.push_back(embed(PointMatrix(embed(q, starts, chosen.primitive_embedding)), starts, behavior_pass));
  }
  return out;
}

std::vector<double> separation_grid(const AutoSelectOptions& o) {
  std::vector<double> out;
  for (int i = 0; i < o.separation_steps; ++i) {
    const double u = static_cast<double>(i) / (o.separation_steps - 1);
    out.push_back(o.min_separation * std::pow(o.max_separation / o.min_separation, u));
  }
  return out;
}

/// Sets `s`'s chosen separation to the geometric middle of the run of separations around
/// `at` with the same cluster count (nested clusterings: the same clusters).
void choose_run(PassSelection& s, int at, double& separation) {
  if (at < 0) {
    s.chosen_separation = separation;
    return;
  }
  const auto same = [&](int i) {
    return i >= 0 && i < static_cast<int>(s.clusters.size()) &&
           s.clusters[static_cast<size_t>(i)] == s.clusters[static_cast<size_t>(at)];
  };
  int first = at, last = at;
  while (same(first - 1)) --first;
  while (same(last + 1)) ++last;
  s.plateau_first = first;
  s.plateau_last = last;
  separation = std::sqrt(s.separations[static_cast<size_t>(first)] * s.separations[static_cast<size_t>(last)]);
  s.chosen_separation = separation;
}

struct BehaviorScores {
  std::vector<int> clusters;
  std::vector<double> modularity, stability, score;
};

/// Sequence modularity and stability of the behavior clusters at every separation, in the
/// first `dims` coordinates.
BehaviorScores score_behaviors(const Eigen::MatrixXd& embedding, const std::vector<Eigen::MatrixXd>& perturbed,
                               int dims, const std::vector<int>& stream_of, const std::vector<double>& separations,
                               const SweepAndPruneOptions& clustering, const AutoSelectOptions& o) {
  BehaviorScores out;
  for (const double sep : separations) {
    SweepAndPruneOptions c = clustering;
    c.relative_separation = sep;
    const Clustering clusters = cluster_sweep_and_prune(embedding.leftCols(dims), c);
    double stability = 0;
    for (const Eigen::MatrixXd& q : perturbed) {
      const Clustering moved = cluster_sweep_and_prune(q.leftCols(dims), c);
      stability += adjusted_rand_index(contingency_table(clusters.label, moved.label));
    }
    out.clusters.push_back(clusters.cluster_count);
    out.modularity.push_back(sequence_modularity(clusters.label, stream_of));
    out.stability.push_back(stability / static_cast<double>(std::max<size_t>(1, perturbed.size())));
    out.score.push_back(behavior_score(out.modularity.back(), out.stability.back(), o));
  }
  return out;
}

/// The behavior dimensions and separation maximising sequence modularity × stability^w (the
/// fewest dimensions and smallest separation on ties). When no clustering follows the order
/// better than chance (every product ≤ 0), every primitive is performed in sequence with the
/// others: one behavior, at the smallest doubling of the largest separation that gives it.
/// The curves kept are the chosen dimension's.
void choose_behavior_separation(const Eigen::MatrixXd& embedding, const std::vector<Eigen::MatrixXd>& perturbed,
                                const std::vector<int>& stream_of, const AutoSelectOptions& o, StIsomapOptions& pass,
                                SweepAndPruneOptions& clustering, PassSelection& s) {
  const std::vector<double> separations = separation_grid(o);
  const int lowest = std::min<int>(o.min_behavior_dims, static_cast<int>(embedding.cols()));
  double best_score = -std::numeric_limits<double>::infinity();
  int best = -1;
  pass.dims = lowest;
  std::vector<BehaviorScores> scores;
  for (int d = lowest; d <= embedding.cols(); ++d) {
    scores.push_back(score_behaviors(embedding, perturbed, d, stream_of, separations, clustering, o));
    double dims_best = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < separations.size(); ++i) {
      const double score = scores.back().score[i];
      dims_best = std::max(dims_best, score);
      if (score > best_score) {
        best_score = score;
        best = static_cast<int>(i);
        pass.dims = d;
      }
    }
    s.dims_score.push_back(dims_best);
  }
  if (best_score <= 0) pass.dims = lowest;
  BehaviorScores& kept = scores[static_cast<size_t>(pass.dims - lowest)];
  s.chosen_dims = pass.dims;
  s.separations = separations;
  s.clusters = kept.clusters;
  s.modularity = kept.modularity;
  s.stability = kept.stability;
  s.score = kept.score;
  if (best_score <= 0) {
    SweepAndPruneOptions c = clustering;
    c.relative_separation = separations.back();
    for (int doubling = 0; doubling < 64 && s.clusters.back() > 1; ++doubling) {
      c.relative_separation *= 2;
      s.separations.push_back(c.relative_separation);
      s.clusters.push_back(cluster_sweep_and_prune(embedding.leftCols(pass.dims), c).cluster_count);
      s.modularity.push_back(0.0);
      s.stability.push_back(std::numeric_limits<double>::quiet_NaN());  // not measured
      s.score.push_back(std::numeric_limits<double>::quiet_NaN());
    }
    best = static_cast<int>(s.separations.size()) - 1;
  }
  choose_run(s, best, clustering.relative_separation);
}

/// The primitive separation whose primitives make the order of performance most predictable:
/// the largest agreement (ARI) between the primitives of consecutive segments and those of
/// their successors (CTN's idea: segments of one primitive are followed by segments of one
/// primitive), among those finer than the behaviors (more primitives: a behavior is made of
/// primitives performed in sequence). The smallest separation on ties.
void choose_primitive_separation(const Eigen::MatrixXd& embedding, const std::vector<int>& behavior_of,
                                 const std::vector<int>& stream_of, const AutoSelectOptions& o,
                                 SweepAndPruneOptions& clustering, PassSelection& s) {
  const int behaviors = 1 + *std::max_element(behavior_of.begin(), behavior_of.end());
  int best = -1;
  for (const double sep : separation_grid(o)) {
    SweepAndPruneOptions c = clustering;
    c.relative_separation = sep;
    const Clustering clusters = cluster_sweep_and_prune(embedding, c);
    const double agreement = successor_agreement(clusters.label, stream_of);
    s.separations.push_back(sep);
    s.clusters.push_back(clusters.cluster_count);
    s.successor_agreement.push_back(agreement);
    if (clusters.cluster_count > std::max(1, behaviors) &&
        (best < 0 || agreement > s.successor_agreement[static_cast<size_t>(best)])) {
      best = static_cast<int>(s.separations.size()) - 1;
    }
  }
  choose_run(s, best, clustering.relative_separation);
}

}  // namespace

AutoSelection select_parameters(const SegmentSet& segments, const VocabularyOptions& base) {
  if (const std::string why = base.auto_options.Validate(); !why.empty())
    throw std::invalid_argument("auto_options." + why);
  const AutoSelectOptions& o = base.auto_options;
  AutoSelection out;
  out.options = base;
  out.options.auto_select = false;
  VocabularyOptions& chosen = out.options;
  const std::vector<Eigen::Index> starts = sequence_starts(segments.stream_of);
  const PointMatrix points = segments.vectors.cast<double>();
  Eigen::MatrixXd first;
  out.evidence.primitives = select_embedding(points, starts, chosen.primitive_embedding, o, first);
  first = first.leftCols(chosen.primitive_embedding.dims).eval();
  Eigen::MatrixXd second;
  out.evidence.behaviors = select_embedding(PointMatrix(first), starts, chosen.behavior_embedding, o, second);
  // Behaviors first (the primitive separation does not change the second pass's input), their
  // dimensions with their separation.
  const std::vector<Eigen::MatrixXd> perturbed =
      perturbed_behavior_embeddings(points, starts, chosen, static_cast<int>(second.cols()), o);
  choose_behavior_separation(second, perturbed, segments.stream_of, o, chosen.behavior_embedding,
                             chosen.behavior_clustering, out.evidence.behaviors);
  const std::vector<int> behavior_of =
      cluster_sweep_and_prune(second.leftCols(chosen.behavior_embedding.dims), chosen.behavior_clustering).label;
  choose_primitive_separation(first, behavior_of, segments.stream_of, o, chosen.primitive_clustering,
                              out.evidence.primitives);
  return out;
}

}  // namespace mv
