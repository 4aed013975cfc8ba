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

struct SessionEvaluation {
  std::string session;
  std::vector<VocabularyScore> scores;
};

/// Scores the stored vocabulary of `session`; with `baselines`, also the same derivation
/// with spatial Isomap and with PCA in place of ST-Isomap (both passes), same clustering.
/// Throws std::invalid_argument when no labels cover the session.
SessionEvaluation evaluate_session(const io::ArchiveReader& archive, const std::string& session,
                                   const io::LabelsFile& labels, const io::Config& config, bool baselines);

nlohmann::json to_json(const SessionEvaluation& evaluation);

}  // namespace mv::jobs
