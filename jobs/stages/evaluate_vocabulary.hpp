#pragma once
// Evaluation of derived vocabularies against labelled segments (method-notes, Metrics):
// primitives by purity beside chance purity and singleton count (segment level: each
// segment takes the label covering most of its frames), behaviors by frame-level NMI and
// ARI (each frame takes its segment's cluster). Labels are actions (`label`) or the
// generator's `primitive,behavior` ground truth.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/eval/clustering_metrics.hpp"
#include "engine/vocab/vocabulary.hpp"
#include "io/archive/archive.hpp"
#include "io/config/config.hpp"
#include "io/labels/labels_csv.hpp"

namespace mv::jobs {

struct VocabularyScore {
  std::string method;  // "st" (the vocabulary), or a baseline "spatial" / "pca"
  ClusteringAgreement primitives;  // segment level, vs primitive (or action) labels
  ClusteringAgreement behaviors;   // frame level, vs behavior (or action) labels
};

/// The vocabulary derived again with one parameter a step away from the value it was
/// derived with (read from its stamp): how far the result moves.
struct SensitivityScore {
  std::string parameter;  // config key path, e.g. "derive.primitive_embedding.k"
  double value = 0.0;     // the stepped value (the derived-with value is in `base_value`)
  double base_value = 0.0;
  VocabularyScore score;
  /// ARI of the segments' primitive and behavior labels against the stored vocabulary's:
  /// stability, which needs no labels.
  double primitive_stability = 0.0;
  double behavior_stability = 0.0;
};

struct SessionEvaluation {
  std::string session;
  std::vector<VocabularyScore> scores;
  std::vector<SensitivityScore> sensitivity;
};

struct EvaluateOptions {
  /// Also the same derivation with spatial Isomap and with PCA in place of ST-Isomap (both
  /// passes), same clustering.
  bool baselines = false;
  /// Also each derive parameter one step either side of its stored value (k ± 1; c_ctn,
  /// c_atn × or ÷ 2; relative separations × or ÷ 1.5), both passes.
  bool sensitivity = false;
};

/// Scores the stored vocabulary of `session` (and what `options` asks for). Throws
/// std::invalid_argument when no labels cover the session.
SessionEvaluation evaluate_session(const io::ArchiveReader& archive, const std::string& session,
                                   const io::LabelsFile& labels, const io::Config& config, const EvaluateOptions& options);

nlohmann::json to_json(const SessionEvaluation& evaluation);

}  // namespace mv::jobs
