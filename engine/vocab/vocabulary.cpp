#include "engine/vocab/vocabulary.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/vocab/auto_select.hpp"
#include "engine/vocab/transition_communities.hpp"

namespace mv {

std::string VocabularyOptions::Validate() const {
  if (std::string why = primitive_embedding.Validate(); !why.empty()) return "primitive_embedding." + why;
  if (std::string why = primitive_clustering.Validate(); !why.empty()) return "primitive_clustering." + why;
  if (std::string why = behavior_embedding.Validate(); !why.empty()) return "behavior_embedding." + why;
  if (std::string why = behavior_clustering.Validate(); !why.empty()) return "behavior_clustering." + why;
  if (std::string why = sampling.Validate(); !why.empty()) return "sampling." + why;
  if (std::string why = hop.Validate(); !why.empty()) return "hop." + why;
  if (std::string why = regimes.Validate(); !why.empty()) return "regimes." + why;
  if (auto_select) {
    if (std::string why = auto_options.Validate(); !why.empty()) return "auto_options." + why;
  }
  return {};
}

std::string_view to_string(BehaviorGrouping grouping) {
  switch (grouping) {
    case BehaviorGrouping::second_pass:
      return "second_pass";
    case BehaviorGrouping::transitions:
      return "transitions";
    case BehaviorGrouping::regimes:
      return "regimes";
  }
  return "unknown";
}

std::vector<Eigen::Index> sequence_starts(const std::vector<int>& stream_of) {
  std::vector<Eigen::Index> starts;
  for (std::size_t i = 1; i < stream_of.size(); ++i) {
    if (stream_of[i] != stream_of[i - 1]) starts.push_back(static_cast<Eigen::Index>(i));
  }
  return starts;
}

namespace {

// A session with few segments still embeds: k is capped at N − 1 and the dimensions at
// N − 2 (what classical MDS can give), both recorded in the summary; fewer than 3 segments
// embed at the origin (one group), with the reason in the summary's message.
StIsomapResult embed(PointMatrix points, const std::vector<Eigen::Index>& starts, StIsomapOptions options,
                     const char* pass, std::vector<std::string>& notes, bool note_fewer_dims,
                     const decltype(VocabularyOptions::primitive_pass)& embedder = {}) {
  const Eigen::Index n = points.rows();
  if (n < 3) {
    StIsomapResult few;
    few.embedding = Eigen::MatrixXd::Zero(n, 1);
    few.summary.status = StIsomapStatus::ok;
    few.summary.mode = options.mode;
    few.summary.points = n;
    few.summary.input_dims = points.cols();
    few.summary.message = std::string(pass) + " embedding: " + std::to_string(n) +
                          " segments are too few to embed (3 needed); they sit at the origin";
    notes.push_back(few.summary.message);
    return few;
  }
  const int asked = options.dims;
  options.dims = static_cast<int>(std::min<Eigen::Index>(options.dims, n - 2));
  if (options.mode == EmbeddingMode::pca)
    options.dims = static_cast<int>(std::min<Eigen::Index>(options.dims, points.cols()));
  if (options.dims < asked && note_fewer_dims) {
    notes.push_back(std::string(pass) + " embedding: " + std::to_string(n) + " segments give " +
                    std::to_string(options.dims) + " of the " + std::to_string(asked) + " dimensions asked");
  }
  if (options.neighborhood == NeighborhoodType::k_nearest) {
    options.k = static_cast<int>(std::min<Eigen::Index>(options.k, n - 1 - 2 * options.trivial_window));
    if (options.k < 1)
      throw std::invalid_argument(std::string(pass) + " embedding: too few segments for the trivial window");
  }
  StIsomapResult result =
      embedder ? embedder(std::move(points), starts, options) : st_isomap(std::move(points), starts, options);
  if (result.summary.status != StIsomapStatus::ok) {
    throw std::runtime_error(std::string(pass) + " embedding failed: " + result.summary.message);
  }
  return result;
}

/// Each segment's behavior = its primitive's transition community, as a Clustering of the
/// segments without separation. Communities are numbered by their lowest primitive and
/// primitives by first temporal appearance, so the community ids already are numbered by
/// first temporal appearance, as a Clustering's labels must be.
Clustering behaviors_from_transitions(const Eigen::MatrixXi& counts, const std::vector<int>& primitive_of) {
  const TransitionCommunities communities = transition_communities(counts);
  std::vector<int> label;
  for (const int p : primitive_of) label.push_back(communities.community_of[static_cast<size_t>(p)]);
  return clustering_of_labels(std::move(label), communities.community_count);
}

}  // namespace

Vocabulary derive_vocabulary(const SegmentSet& segments, const VocabularyOptions& options) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument(why);
  const Eigen::MatrixXf& segment_vectors = segments.vectors;
  const std::vector<int>& stream_of = segments.stream_of;
  const int normalized_frames = segments.normalized_frames;
  const Eigen::Index n = segment_vectors.rows();
  if (static_cast<Eigen::Index>(stream_of.size()) != n || static_cast<Eigen::Index>(segments.durations_s.size()) != n) {
    throw std::invalid_argument("derive_vocabulary: " + std::to_string(n) + " segments but " +
                                std::to_string(stream_of.size()) + " stream indices and " +
                                std::to_string(segments.durations_s.size()) + " durations");
  }
  if (normalized_frames < 1 || segment_vectors.cols() % normalized_frames != 0) {
    throw std::invalid_argument("derive_vocabulary: segment vectors of " + std::to_string(segment_vectors.cols()) +
                                " values are not normalized_frames = " + std::to_string(normalized_frames) +
                                " frames of whole DOFs");
  }
  if (options.auto_select) {
    const AutoSelection chosen = select_parameters(segments, options);
    Vocabulary v = derive_vocabulary(segments, chosen.options);
    v.selection = chosen.evidence;
    return v;
  }
  const std::vector<Eigen::Index> starts = sequence_starts(stream_of);
  Vocabulary v;
  v.primitive_k = options.primitive_embedding.k;
  v.primitive_dims = options.primitive_embedding.dims;  // as given; embedding1.cols() is what was used
  v.primitive_separation = options.primitive_clustering.relative_separation;
  v.behavior_k = options.behavior_embedding.k;
  v.behavior_dims = options.behavior_embedding.dims;
  v.behavior_separation = options.behavior_clustering.relative_separation;

  // Pass 1: primitive feature groups.
  StIsomapResult first = embed(segment_vectors.cast<double>(), starts, options.primitive_embedding, "primitive",
                               v.notes, true, options.primitive_pass);
  v.embedding1 = std::move(first.embedding);
  v.primitive_summary = first.summary;
  v.primitive_eigenvalues = first.eigenvalues;
  v.primitive_residual_variance = first.residual_variance;
  v.primitive_clustering = cluster_sweep_and_prune(v.embedding1, options.primitive_clustering);
  v.primitive_of = v.primitive_clustering.label;
  v.primitive_count = v.primitive_clustering.cluster_count;
  v.primitives = build_primitive_modules(v.embedding1, v.primitive_of, v.primitive_count, segment_vectors,
                                         segments.durations_s, options.sampling);

  v.transition_counts = transition_counts(v.primitive_of, stream_of, v.primitive_count);
  if (options.behavior_grouping == BehaviorGrouping::regimes) {
    // Behaviors as regimes of the whole-body statistics in time, not from the first embedding.
    if (segments.statistics.rows() != n) {
      throw std::invalid_argument(
          "derive_vocabulary: behavior_grouping regimes needs the segments' statistics (" +
          (segments.statistics_missing.empty()
               ? std::to_string(segments.statistics.rows()) + " rows for " + std::to_string(n) + " segments"
               : segments.statistics_missing) +
          ")");
    }
    StIsomapResult regime = embed(
        standardized_columns(segments.statistics, segments.statistic_is_angle, options.regimes.min_angle_spread_deg),
        starts, options.regimes.embedding, "regime", v.notes,
        false);  // asks for more dimensions than short takes have: no news
    v.embedding2 = temporal_context(regime.embedding, stream_of, options.regimes.context_segments);
    v.behavior_summary = regime.summary;
    v.behavior_eigenvalues = regime.eigenvalues;
    v.behavior_residual_variance = regime.residual_variance;
    RegimeChoice choice = choose_regimes(v.embedding2, options.regimes);
    v.behavior_clustering = std::move(choice.clustering);
    v.regime_counts = std::move(choice.counts_tried);
    v.regime_silhouettes = std::move(choice.silhouettes);
  } else {
    // Pass 2: behavior feature groups, over the first embedding in the same temporal order.
    StIsomapResult second = embed(v.embedding1, starts, options.behavior_embedding, "behavior", v.notes, true);
    v.embedding2 = std::move(second.embedding);
    v.behavior_summary = second.summary;
    v.behavior_eigenvalues = second.eigenvalues;
    v.behavior_residual_variance = second.residual_variance;
    if (options.behavior_grouping == BehaviorGrouping::transitions) {
      v.behavior_clustering = behaviors_from_transitions(v.transition_counts, v.primitive_of);
    } else {
      v.behavior_clustering = cluster_sweep_and_prune(v.embedding2, options.behavior_clustering);
    }
  }
  v.behavior_of = v.behavior_clustering.label;
  v.behavior_count = v.behavior_clustering.cluster_count;
  v.behaviors = behaviors_from_labels(v.behavior_of, v.behavior_count, v.primitive_of);

  // Transitions and which of them are possible without a large hop.
  v.transitions = transition_probabilities(v.transition_counts);
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> tested =
      (v.transition_counts.array() > 0).cast<std::uint8_t>();
  for (const Behavior& b : v.behaviors) {
    for (int x : b.components) {
      for (int y : b.components) tested(x, y) = 1;
    }
  }
  v.valid = valid_transitions(v.primitives, normalized_frames, tested, options.hop);
  return v;
}

}  // namespace mv
