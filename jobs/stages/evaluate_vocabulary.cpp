#include "jobs/stages/evaluate_vocabulary.hpp"

#include <map>

#include "engine/eval/frame_labels.hpp"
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

}  // namespace

SessionEvaluation evaluate_session(const io::ArchiveReader& archive, const std::string& session,
                                   const io::LabelsFile& labels, const io::Config& config, bool baselines) {
  const io::StoredVocabulary stored = io::read_vocabulary(archive, session);
  const Truth truth = truth_for(archive, session, labels, stored.origin);
  SessionEvaluation out;
  out.session = session;
  out.scores.push_back(score("st", stored.vocabulary, stored.origin, truth));
  if (baselines) {
    const DeriveInput input = derive_input(archive, session);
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
  return j;
}

}  // namespace mv::jobs
