#include "jobs/stages/parameter_sensitivity.hpp"

#include <stdexcept>
#include <utility>

#include "io/archive/archive_layout.hpp"

namespace mv::jobs {

VocabularyOptions derived_with(const io::StoredVocabulary& stored, const std::string& session) {
  const std::string root = io::layout::vocab_path(session);
  return io::parse_config(stored.stamp.params, root + " parameters").derive;
}

std::vector<SensitivityScore> parameter_sensitivity(const io::ArchiveReader& archive,
                                                    const io::StoredVocabulary& stored, const DeriveInput& input,
                                                    const std::string& session, const SessionTruth* truth) {
  const VocabularyOptions base =
      options_chosen(archive, io::layout::vocab_path(session), derived_with(stored, session));
  std::vector<SensitivityScore> out;
  for (const DeriveKnob& knob : derive_knobs()) {
    const double value = knob.get(base);
    for (const double stepped : knob.integer ? std::vector<double>{value - 1, value + 1}
                                             : std::vector<double>{value / knob.factor, value * knob.factor}) {
      VocabularyOptions options = base;
      knob.set(options, stepped);
      options.sampling.samples = 1;               // samples do not enter the scores
      if (!options.Validate().empty()) continue;  // e.g. k = 0
      SensitivityScore s;
      s.parameter = knob.key;
      s.value = stepped;
      s.base_value = value;
      try {
        const Vocabulary v = derive_vocabulary(input.segments, options);
        s.primitives = v.primitive_count;
        s.primitive_singletons = v.primitive_clustering.singleton_count();
        s.behaviors = v.behavior_count;
        s.behavior_singletons = v.behavior_clustering.singleton_count();
        s.primitive_stability = compare_clusterings(stored.vocabulary.primitive_of, v.primitive_of).adjusted_rand_index;
        s.behavior_stability = compare_clusterings(stored.vocabulary.behavior_of, v.behavior_of).adjusted_rand_index;
        if (truth != nullptr) s.score = score_vocabulary("st", v, input.origin, *truth);
      } catch (const std::runtime_error&) {
        continue;  // an embedding that fails at this setting: no result to compare
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace mv::jobs
