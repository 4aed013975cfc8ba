#pragma once
// The derive stage: a session's stored segments become its vocabulary (primitives,
// behaviors, transitions) under /vocab/<session>; one commit per session.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/vocab/vocabulary.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/config/config.hpp"
#include "jobs/stages/segment_stage.hpp"

namespace mv::jobs {

/// The segments of a session as derivation takes them, with where each came from.
struct DeriveInput {
  SegmentSet segments;
  io::SegmentOrigin origin;
  std::vector<std::string> dof_names;
  /// Quantities behind segments.statistics (segment_statistics.hpp), in column order.
  std::vector<std::string> statistic_names;
};

/// Assembles the session's stored segmentation (streams in order) into one segment set, with
/// each segment's whole-body statistics read from the stream's frames.
DeriveInput derive_input(const io::ArchiveReader& archive, const std::string& session);

/// The stamp /vocab/<session> would carry: derive parameters over the streams' segment stamps.
io::StageStamp derive_stamp(const io::ArchiveReader& archive, const std::string& session, const io::Config& config);

/// `derived_with` (the options in a vocabulary's stamp) with what derive.auto chose applied:
/// each pass's k, dims and relative separation, read from the summary stored at
/// `vocab_root` (vocabulary_summary()) rather than chosen again. Unchanged when auto is off.
VocabularyOptions options_chosen(const io::ArchiveReader& archive, const std::string& vocab_root,
                                 VocabularyOptions derived_with);

/// Counts, group sizes, per-pass summaries and parameters of a vocabulary, for people and scripts.
nlohmann::json vocabulary_summary(const std::string& session, const Vocabulary& vocabulary, const DeriveInput& input,
                                  const io::Config& config);

/// Runs the stage over `sessions` (empty = all with a segmentation), skipping current ones
/// unless `force`. Sessions without segments are reported as failed.
StageSummary run_derive_stage(io::ArchiveWriter& archive, const io::Config& config,
                              const std::vector<std::string>& sessions, bool force);

}  // namespace mv::jobs
