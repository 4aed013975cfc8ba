#pragma once
// Scores of a vocabulary against labelled segments (method-notes, Metrics), shared by
// `evaluate` and `tune`: primitives at segment level (each segment takes the label covering
// most of its frames), behaviors at frame level (each frame takes its segment's behavior).
// Labels are actions (`label`) or the generator's `primitive,behavior` ground truth.

#include <stdexcept>
#include <string>
#include <vector>

#include "engine/eval/clustering_metrics.hpp"
#include "engine/vocab/vocabulary.hpp"
#include "io/archive/archive.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/labels/labels_csv.hpp"

namespace mv::jobs {

/// The labels of one session, on its segments and frames.
struct SessionTruth {
  /// Per segment: the majority primitive (or action) label.
  std::vector<int> segment_primitive;
  /// Per frame of every stream, in session order: the behavior (or action) label.
  std::vector<int> frame_behavior;
  /// Where each stream starts on the concatenated frame axis.
  std::vector<std::int64_t> stream_offset;
};

/// No label row covers the session (a session to skip, not a damaged input).
struct NoLabelsError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Throws NoLabelsError when no labels cover the session.
SessionTruth session_truth(const io::ArchiveReader& archive, const std::string& session, const io::LabelsFile& labels,
                           const io::SegmentOrigin& origin);

struct VocabularyScore {
  std::string method;              // "st" (the vocabulary), or a baseline "spatial" / "pca"
  ClusteringAgreement primitives;  // segment level, vs primitive (or action) labels
  ClusteringAgreement behaviors;   // frame level, vs behavior (or action) labels
};

VocabularyScore score_vocabulary(const std::string& method, const Vocabulary& vocabulary,
                                 const io::SegmentOrigin& origin, const SessionTruth& truth);

/// A numeric derive parameter by config key path, and how to reach it in the options.
struct DeriveKnob {
  const char* key;
  double (*get)(const VocabularyOptions&);
  void (*set)(VocabularyOptions&, double);
  bool integer;  // steps of ±1, else × and ÷ `factor`
  double factor;
};

/// k, c_ctn and relative separation of the primitive pass; k, c_ctn, c_atn and relative
/// separation of the behavior pass.
const std::vector<DeriveKnob>& derive_knobs();

}  // namespace mv::jobs
