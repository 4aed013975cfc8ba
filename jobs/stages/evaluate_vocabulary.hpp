#pragma once
// Evaluation of derived vocabularies against labelled segments (vocabulary_scoring.hpp):
// the stored vocabulary, and on request the baselines and each parameter's sensitivity.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/config/config.hpp"
#include "jobs/stages/parameter_sensitivity.hpp"
#include "jobs/stages/vocabulary_scoring.hpp"

namespace mv::jobs {

struct SessionEvaluation {
  std::string session;
  std::vector<VocabularyScore> scores;
  std::vector<SensitivityScore> sensitivity;
};

struct EvaluateOptions {
  /// Also the same derivation with spatial Isomap and with PCA in place of ST-Isomap (both
  /// passes), with the vocabulary's parameters and, if it was derived with derive.auto, the
  /// same label-free selection.
  bool baselines = false;
  /// Also each derive parameter one step either side of its stored value (k ± 1; c_ctn,
  /// c_atn × or ÷ 2; relative separations × or ÷ 1.5), both passes.
  bool sensitivity = false;
};

/// Scores the stored vocabulary of `session` (and what `options` asks for). Throws
/// NoLabelsError when no labels cover the session.
SessionEvaluation evaluate_session(const io::ArchiveReader& archive, const std::string& session,
                                   const io::LabelsFile& labels, const EvaluateOptions& options);

nlohmann::json to_json(const SessionEvaluation& evaluation);

}  // namespace mv::jobs
