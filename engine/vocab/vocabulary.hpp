#pragma once
// Deriving a session's motion vocabulary (paper §4.2-4.3): spatio-temporal Isomap over
// the normalised segments and sweep-and-prune clustering give primitive feature groups,
// which become primitive motion modules; a second ST-Isomap pass over the first
// embedding collapses primitives performed in sequence into behavior feature groups,
// which become meta-level behaviors with transition probabilities. Optionally the behaviors
// are instead the communities of the primitive transition graph (BehaviorGrouping::
// transitions, transition_communities.hpp) or regimes of the segments' whole-body statistics
// in time (BehaviorGrouping::regimes, regimes.hpp).

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/cluster/sweep_and_prune.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "engine/vocab/behavior.hpp"
#include "engine/vocab/primitive_module.hpp"
#include "engine/vocab/regimes.hpp"
#include "engine/vocab/selection.hpp"

namespace mv {

/// Where meta-level behaviors come from.
enum class BehaviorGrouping {
  /// The paper's: a second ST-Isomap pass over the first embedding, then clustering.
  second_pass,
  /// Communities of the primitive transition graph (transition_communities.hpp); the second
  /// pass still runs, for its embedding, but does not group.
  transitions,
  /// Regimes of the segments' whole-body statistics in time (regimes.hpp); the second pass
  /// does not run, and embedding2 is the regimes' embedding with temporal context.
  regimes,
};
/// "second_pass", "transitions" or "regimes", as in the config.
std::string_view to_string(BehaviorGrouping grouping);

struct VocabularyOptions {
  /// First pass (method-notes): k = 8, c_ctn = 100, c_atn < 0 (keep the spatial distance of
  /// adjacent temporal neighbours), 3 dimensions. Components are joined so a session whose
  /// streams share no neighbours still embeds.
  StIsomapOptions primitive_embedding = [] {
    StIsomapOptions o;
    o.k = 8;
    o.c_ctn = 100;
    o.c_atn = -1;
    o.dims = 3;
    o.join_components = true;
    return o;
  }();
  /// Primitive clusters: boxes of 0.02 × the embedding's RMS radius.
  SweepAndPruneOptions primitive_clustering = [] {
    SweepAndPruneOptions o;
    o.relative_separation = 0.02;
    return o;
  }();
  /// Second pass: k = 4, c_ctn = 1000, c_atn = 10 (primitives performed in sequence
  /// collapse; primitives do not decompose), 2 dimensions.
  StIsomapOptions behavior_embedding = [] {
    StIsomapOptions o;
    o.k = 4;
    o.c_ctn = 1000;
    o.c_atn = 10;
    o.dims = 2;
    o.join_components = true;
    return o;
  }();
  /// Behavior clusters: 0.05 × RMS radius.
  SweepAndPruneOptions behavior_clustering = [] {
    SweepAndPruneOptions o;
    o.relative_separation = 0.05;
    return o;
  }();
  BehaviorGrouping behavior_grouping = BehaviorGrouping::second_pass;
  RegimeOptions regimes;
  PrimitiveSamplingOptions sampling;
  HopOptions hop;
  /// Choose both passes' k, dimensions and relative separation from the data
  /// (auto_select.hpp) instead of the values above; the choice is kept in
  /// Vocabulary::selection.
  bool auto_select = false;
  AutoSelectOptions auto_options;
  /// How the first pass embeds once its options are final (k capped by the segment count);
  /// empty = st_isomap. The global vocabulary sets it to keep the pass's geodesics for the
  /// next derive after sessions are appended (st_isomap_update.hpp).
  std::function<StIsomapResult(PointMatrix, const std::vector<Eigen::Index>&, const StIsomapOptions&)> primitive_pass;

  std::string Validate() const;
};

struct Vocabulary {
  // Primitives (first pass).
  Eigen::MatrixXd embedding1;
  std::vector<int> primitive_of;
  int primitive_count = 0;
  std::vector<PrimitiveModule> primitives;
  StIsomapSummary primitive_summary;
  Eigen::VectorXd primitive_eigenvalues;
  Eigen::VectorXd primitive_residual_variance;
  Clustering primitive_clustering;
  // Behaviors: the second embedding (the second pass's, or the regimes') and the behavior
  // groups (its clusters, the transition communities or the regimes, as a Clustering).
  Eigen::MatrixXd embedding2;
  std::vector<int> behavior_of;
  int behavior_count = 0;
  std::vector<Behavior> behaviors;
  StIsomapSummary behavior_summary;
  Eigen::VectorXd behavior_eigenvalues;
  Eigen::VectorXd behavior_residual_variance;
  Clustering behavior_clustering;
  /// With regimes: the numbers of behaviors tried and their mean silhouettes.
  std::vector<int> regime_counts;
  std::vector<double> regime_silhouettes;
  // Transitions between primitives.
  Eigen::MatrixXi transition_counts;
  Eigen::MatrixXd transitions;
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> valid;
  /// What a short take changed (fewer dimensions than asked, segments too few to embed).
  std::vector<std::string> notes;
  /// With auto_select: what was chosen and why.
  std::optional<ParameterSelection> selection;
  /// k, dimensions and relative separations the passes were given (with auto_select, the
  /// chosen ones; k is further capped at N − 1 on tiny sessions).
  int primitive_k = 0, primitive_dims = 0, behavior_k = 0, behavior_dims = 0;
  double primitive_separation = 0.0, behavior_separation = 0.0;
};

/// A session's segments as derivation sees them.
struct SegmentSet {
  /// One row per segment in temporal order (all streams of the session, stream after
  /// stream), `normalized_frames` × dofs values each, frame-major.
  Eigen::MatrixXf vectors;
  /// The stream of each segment (non-decreasing; a change is a sequence break).
  std::vector<int> stream_of;
  /// Duration of each segment in its stream, seconds.
  std::vector<double> durations_s;
  int normalized_frames = 100;
  /// Whole-body statistics of each segment (segment_statistics.hpp), one row per segment;
  /// needed by BehaviorGrouping::regimes only (empty otherwise).
  Eigen::MatrixXd statistics;
  /// Per statistics column: 1 when it is of a rotation channel (degrees), else 0.
  std::vector<std::uint8_t> statistic_is_angle;
  /// Why there are no statistics, when there are none (e.g. streams of other channels).
  std::string statistics_missing;
};

/// Throws std::invalid_argument on bad options or input, std::runtime_error when an
/// embedding fails (message from the ST-Isomap summary).
Vocabulary derive_vocabulary(const SegmentSet& segments, const VocabularyOptions& options);

/// Indices where a new stream starts (for ST-Isomap's sequence breaks).
std::vector<Eigen::Index> sequence_starts(const std::vector<int>& stream_of);

}  // namespace mv
