#include "jobs/stages/vocabulary_scoring.hpp"

#include <map>
#include <stdexcept>

#include "engine/eval/frame_labels.hpp"

namespace mv::jobs {

namespace {

int id_of(std::map<std::string, int>& ids, const std::string& name) {
  return ids.emplace(name, static_cast<int>(ids.size())).first->second;
}

}  // namespace

SessionTruth session_truth(const io::ArchiveReader& archive, const std::string& session, const io::LabelsFile& labels,
                           const io::SegmentOrigin& origin) {
  const io::SessionInfo info = archive.session(session);
  SessionTruth t;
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
  if (!any) throw NoLabelsError("no labels for session '" + session + "'");
  for (std::size_t i = 0; i < origin.stream_of.size(); ++i) {
    const FrameRange segment{origin.start[i], origin.end[i]};
    t.segment_primitive.push_back(majority_labels(std::span(&segment, 1), primitive_ranges[origin.stream_of[i]])[0]);
  }
  return t;
}

VocabularyScore score_vocabulary(const std::string& method, const Vocabulary& v, const io::SegmentOrigin& origin,
                                 const SessionTruth& t) {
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

const std::vector<DeriveKnob>& derive_knobs() {
  static const std::vector<DeriveKnob> all = {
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

}  // namespace mv::jobs
