#pragma once
// A session's vocabulary in the archive, under /vocab/<session>/ (ARCHITECTURE.md):
// which stream and frames each segment came from, both embeddings, primitive and
// behavior labels, primitive samples, behaviors with their components, transitions and
// their validity, with the parameters and inputs they were derived from.

#include <string>
#include <vector>

#include "engine/vocab/vocabulary.hpp"
#include "io/archive/archive.hpp"
#include "io/archive/segmentation_store.hpp"

namespace mv::io {

/// Where each segment of a session came from.
struct SegmentOrigin {
  std::vector<int> stream_of;
  std::vector<std::int64_t> start;
  std::vector<std::int64_t> end;
};

struct StoredVocabulary {
  Vocabulary vocabulary;
  SegmentOrigin origin;
  std::vector<std::string> dof_names;
  int normalized_frames = 0;
  StageStamp stamp;
};

/// Writes /vocab/<session> (replacing an earlier one); the caller commits.
/// `summary_json` is stored as the group's `summary` attribute.
void write_vocabulary(ArchiveWriter& archive, const std::string& session, const Vocabulary& vocabulary,
                      const SegmentOrigin& origin, const std::vector<std::string>& dof_names, int normalized_frames,
                      const StageStamp& stamp, const std::string& summary_json);

bool has_vocabulary(const ArchiveReader& archive, const std::string& session);
StageStamp read_vocabulary_stamp(const ArchiveReader& archive, const std::string& session);

/// Reads a stored vocabulary: embeddings, labels, primitives with their samples (not the
/// exemplar vectors, which live in the streams' normalized datasets), behaviors,
/// transitions and validity. Throws ArchiveError when absent or inconsistent.
StoredVocabulary read_vocabulary(const ArchiveReader& archive, const std::string& session);

}  // namespace mv::io
