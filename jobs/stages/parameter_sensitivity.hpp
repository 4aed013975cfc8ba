#pragma once
// How a vocabulary moves one step either side of each derive parameter it was derived with
// (issue #12's sensitivity): the session derived again per step, its cluster counts, and the
// stability of its labels against the stored ones, which needs no labels. `evaluate
// --sensitivity` adds the scores against labels; the report shows the label-free part.

#include <string>
#include <vector>

#include "io/archive/vocabulary_store.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/vocabulary_scoring.hpp"

namespace mv::jobs {

struct SensitivityScore {
  std::string parameter;  // config key path, e.g. "derive.primitive_embedding.k"
  double value = 0.0;     // the stepped value (the derived-with value is in `base_value`)
  double base_value = 0.0;
  int primitives = 0, primitive_singletons = 0;
  int behaviors = 0, behavior_singletons = 0;
  /// ARI of the segments' primitive and behavior labels against the stored vocabulary's.
  double primitive_stability = 0.0;
  double behavior_stability = 0.0;
  /// Against labels, when they were given.
  VocabularyScore score;
};

/// Each knob of derive_knobs() one step either side (k ± 1; c_ctn, c_atn × or ÷ 2; relative
/// separations × or ÷ 1.5) of the parameters `stored` was derived with (with derive.auto, the
/// values it chose). Steps that are invalid or whose embedding fails are left out. `truth`
/// (may be null): also score each against labels.
std::vector<SensitivityScore> parameter_sensitivity(const io::ArchiveReader& archive,
                                                    const io::StoredVocabulary& stored, const DeriveInput& input,
                                                    const std::string& session, const SessionTruth* truth = nullptr);

/// The derive parameters the vocabulary of `session` was derived with (derive.auto as it was).
VocabularyOptions derived_with(const io::StoredVocabulary& stored, const std::string& session);

}  // namespace mv::jobs
