#include "jobs/stages/evaluate_vocabulary.hpp"

#include <stdexcept>

#include "io/archive/archive_layout.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/parameter_sensitivity.hpp"

namespace mv::jobs {

SessionEvaluation evaluate_session(const io::ArchiveReader& archive, const std::string& session,
                                   const io::LabelsFile& labels, const EvaluateOptions& evaluate) {
  const io::StoredVocabulary stored = io::read_vocabulary(archive, session);
  const SessionTruth truth = session_truth(archive, session, labels, stored.origin);
  SessionEvaluation out;
  out.session = session;
  out.scores.push_back(score_vocabulary("st", stored.vocabulary, stored.origin, truth));
  if (!evaluate.sensitivity && !evaluate.baselines) return out;
  const DeriveInput input = derive_input(archive, session);  // read once for both
  if (evaluate.sensitivity) out.sensitivity = parameter_sensitivity(archive, stored, input, session, &truth);
  if (evaluate.baselines) {
    // Under the same rules: the vocabulary's parameters, and with derive.auto the baseline's
    // own k, dimensions and separations chosen the same way from its own embeddings.
    for (EmbeddingMode mode : {EmbeddingMode::spatial, EmbeddingMode::pca}) {
      VocabularyOptions options = derived_with(stored, session);
      options.primitive_embedding.mode = mode;
      options.behavior_embedding.mode = mode;
      options.regimes.embedding.mode = mode;
      options.sampling.samples = 1;  // samples do not enter the scores
      out.scores.push_back(score_vocabulary(std::string(to_string(mode)), derive_vocabulary(input.segments, options),
                                            input.origin, truth));
    }
  }
  return out;
}

nlohmann::json to_json(const SessionEvaluation& e) {
  auto agreement = [](const ClusteringAgreement& a) {
    return nlohmann::json{{"items", a.item_count},
                          {"classes", a.class_count},
                          {"clusters", a.cluster_count},
                          {"singletons", a.singleton_clusters},
                          {"purity", a.purity},
                          {"chance_purity", a.chance_purity},
                          {"nmi", a.normalized_mutual_information},
                          {"ari", a.adjusted_rand_index}};
  };
  nlohmann::json j{{"session", e.session}, {"scores", nlohmann::json::array()}};
  for (const VocabularyScore& s : e.scores) {
    j["scores"].push_back(
        {{"method", s.method}, {"primitives", agreement(s.primitives)}, {"behaviors", agreement(s.behaviors)}});
  }
  if (!e.sensitivity.empty()) {
    j["sensitivity"] = nlohmann::json::array();
    for (const SensitivityScore& s : e.sensitivity) {
      j["sensitivity"].push_back({{"parameter", s.parameter},
                                  {"value", s.value},
                                  {"derived_with", s.base_value},
                                  {"primitives", agreement(s.score.primitives)},
                                  {"behaviors", agreement(s.score.behaviors)},
                                  {"primitive_stability_ari", s.primitive_stability},
                                  {"behavior_stability_ari", s.behavior_stability}});
    }
  }
  return j;
}

}  // namespace mv::jobs
