#include "jobs/stages/evaluate_vocabulary.hpp"

#include <map>
#include <stdexcept>

#include "engine/eval/frame_labels.hpp"
#include "engine/vocab/auto_select.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/stages/derive_stage.hpp"

namespace mv::jobs {

namespace {

struct Truth {
  // Per segment: majority primitive (or action) label; per frame of every stream, in
  // session order: behavior (or action) label.
  std::vector<int> segment_primitive;
  std::vector<int> frame_behavior;
  // Frame ranges of each stream within the concatenated frame axis.
  std::vector<std::int64_t> stream_offset;
};

int id_of(std::map<std::string, int>& ids, const std::string& name) {
  return ids.emplace(name, static_cast<int>(ids.size())).first->second;
}

Truth truth_for(const io::ArchiveReader& archive, const std::string& session, const io::LabelsFile& labels,
                const io::SegmentOrigin& origin) {
  const io::SessionInfo info = archive.session(session);
  Truth t;
  std::map<std::string, int> primitive_ids, behavior_ids;
  std::vector<std::vector<LabelledRange>> primitive_ranges(info.streams.size()), behavior_ranges(info.streams.size());
  std::int64_t offset = 0;
  bool any = false;
  for (std::size_t s = 0; s < info.streams.size(); ++s) {
    t.stream_offset.push_back(offset);
    const auto rows = io::rows_for_stream(labels, session, info.streams[s].name, info.streams.size() == 1);
    for (const io::LabelRow& row : rows) {
      any = true;
      const std::string behavior = labels.has_primitive_behavior ? row.behavior : row.label;
      primitive_ranges[s].push_back({row.start_frame, row.end_frame, id_of(primitive_ids, row.label)});
      behavior_ranges[s].push_back({row.start_frame, row.end_frame, id_of(behavior_ids, behavior)});
    }
    const std::vector<int> frames = frame_labels(behavior_ranges[s], info.streams[s].n_frames);
    t.frame_behavior.insert(t.frame_behavior.end(), frames.begin(), frames.end());
    offset += info.streams[s].n_frames;
  }
  if (!any) throw std::invalid_argument("no labels for session '" + session + "'");
  for (std::size_t i = 0; i < origin.stream_of.size(); ++i) {
    const FrameRange segment{origin.start[i], origin.end[i]};
    t.segment_primitive.push_back(majority_labels(std::span(&segment, 1), primitive_ranges[origin.stream_of[i]])[0]);
  }
  return t;
}

VocabularyScore score(const std::string& method, const Vocabulary& v, const io::SegmentOrigin& origin, const Truth& t) {
  VocabularyScore s;
  s.method = method;
  const LabelledPairs primitives = labelled_pairs(t.segment_primitive, v.primitive_of);
  s.primitives = compare_clusterings(primitives.reference, primitives.clusters);
  std::vector<int> frame_cluster(t.frame_behavior.size(), kUnlabelled);
  for (std::size_t i = 0; i < origin.stream_of.size(); ++i) {
    const std::int64_t base = t.stream_offset[origin.stream_of[i]];
    for (std::int64_t f = origin.start[i]; f < origin.end[i]; ++f) frame_cluster[base + f] = v.behavior_of[i];
  }
  const LabelledPairs behaviors = labelled_pairs(t.frame_behavior, frame_cluster);
  s.behaviors = compare_clusterings(behaviors.reference, behaviors.clusters);
  return s;
}

/// One derive parameter, by key path, and how to reach it in the options.
struct Knob {
  const char* key;
  double (*get)(const VocabularyOptions&);
  void (*set)(VocabularyOptions&, double);
  bool integer;  // steps of ±1, else × and ÷ `factor`
  double factor;
};

const std::vector<Knob>& knobs() {
  static const std::vector<Knob> all = {
      {"derive.primitive_embedding.k", [](const VocabularyOptions& o) { return double(o.primitive_embedding.k); },
       [](VocabularyOptions& o, double v) { o.primitive_embedding.k = static_cast<int>(v); }, true, 1.0},
      {"derive.primitive_embedding.c_ctn", [](const VocabularyOptions& o) { return o.primitive_embedding.c_ctn; },
       [](VocabularyOptions& o, double v) { o.primitive_embedding.c_ctn = v; }, false, 2.0},
      {"derive.primitive_clustering.relative_separation",
       [](const VocabularyOptions& o) { return o.primitive_clustering.relative_separation; },
       [](VocabularyOptions& o, double v) { o.primitive_clustering.relative_separation = v; }, false, 1.5},
      {"derive.behavior_embedding.k", [](const VocabularyOptions& o) { return double(o.behavior_embedding.k); },
       [](VocabularyOptions& o, double v) { o.behavior_embedding.k = static_cast<int>(v); }, true, 1.0},
      {"derive.behavior_embedding.c_ctn", [](const VocabularyOptions& o) { return o.behavior_embedding.c_ctn; },
       [](VocabularyOptions& o, double v) { o.behavior_embedding.c_ctn = v; }, false, 2.0},
      {"derive.behavior_embedding.c_atn", [](const VocabularyOptions& o) { return o.behavior_embedding.c_atn; },
       [](VocabularyOptions& o, double v) { o.behavior_embedding.c_atn = v; }, false, 2.0},
      {"derive.behavior_clustering.relative_separation",
       [](const VocabularyOptions& o) { return o.behavior_clustering.relative_separation; },
       [](VocabularyOptions& o, double v) { o.behavior_clustering.relative_separation = v; }, false, 1.5},
  };
  return all;
}

/// ARI of two labelings of the same segments.
double stability(const std::vector<int>& a, const std::vector<int>& b) {
  return compare_clusterings(a, b).adjusted_rand_index;
}

std::vector<SensitivityScore> sensitivity(const io::StoredVocabulary& stored, const DeriveInput& input, const Truth& truth,
                                          const std::string& session) {
  // The parameters the vocabulary was derived with, not the command's config.
  VocabularyOptions base = io::parse_config(stored.stamp.params, "/vocab/" + session + " parameters").derive;
  if (base.auto_select) base = select_parameters(input.segments, base).options;  // the values it chose
  std::vector<SensitivityScore> out;
  for (const Knob& knob : knobs()) {
    const double value = knob.get(base);
    for (const double stepped : knob.integer ? std::vector<double>{value - 1, value + 1}
                                             : std::vector<double>{value / knob.factor, value * knob.factor}) {
      VocabularyOptions options = base;
      knob.set(options, stepped);
      options.sampling.samples = 1;  // samples do not enter the scores
      if (!options.Validate().empty()) continue;  // e.g. k = 0
      SensitivityScore s;
      s.parameter = knob.key;
      s.value = stepped;
      s.base_value = value;
      try {
        const Vocabulary v = derive_vocabulary(input.segments, options);
        s.score = score("st", v, input.origin, truth);
        s.primitive_stability = stability(stored.vocabulary.primitive_of, v.primitive_of);
        s.behavior_stability = stability(stored.vocabulary.behavior_of, v.behavior_of);
      } catch (const std::runtime_error&) {
        continue;  // an embedding that fails at this setting: no result to compare
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace

SessionEvaluation evaluate_session(const io::ArchiveReader& archive, const std::string& session,
                                   const io::LabelsFile& labels, const io::Config& config, const EvaluateOptions& evaluate) {
  const io::StoredVocabulary stored = io::read_vocabulary(archive, session);
  const Truth truth = truth_for(archive, session, labels, stored.origin);
  SessionEvaluation out;
  out.session = session;
  out.scores.push_back(score("st", stored.vocabulary, stored.origin, truth));
  if (!evaluate.sensitivity && !evaluate.baselines) return out;
  const DeriveInput input = derive_input(archive, session);  // read once for both
  if (evaluate.sensitivity) out.sensitivity = sensitivity(stored, input, truth, session);
  if (evaluate.baselines) {
    for (EmbeddingMode mode : {EmbeddingMode::spatial, EmbeddingMode::pca}) {
      VocabularyOptions options = config.derive;
      options.primitive_embedding.mode = mode;
      options.behavior_embedding.mode = mode;
      options.sampling.samples = 1;  // samples do not enter the scores
      out.scores.push_back(score(std::string(to_string(mode)), derive_vocabulary(input.segments, options), input.origin, truth));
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
    j["scores"].push_back({{"method", s.method}, {"primitives", agreement(s.primitives)}, {"behaviors", agreement(s.behaviors)}});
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
