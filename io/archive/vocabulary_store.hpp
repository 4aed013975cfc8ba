#pragma once
// A session's vocabulary in the archive, under /vocab/<session>/ (ARCHITECTURE.md; the
// datasets are listed in archive_layout.hpp): which stream and frames each segment came
// from, both embeddings, primitive and behavior labels, each primitive's sample points with
// their Shepard weights over its exemplars (not the sampled trajectories, which are mixed
// on demand from the streams' normalized segments), behaviors with their components,
// transitions and their validity, with the parameters and inputs they were derived from.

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

/// The first pass of a stored vocabulary only (session or _global): where its segments came
/// from, their primitive embedding and labels, with the DOFs and stamp. No exemplar vectors
/// are read, so this works for the global vocabulary too (its segments span sessions).
struct StoredPrimitiveEmbedding {
  SegmentOrigin origin;
  Eigen::MatrixXd embedding;
  std::vector<int> primitive_of;
  int primitive_count = 0;
  std::vector<std::string> dof_names;
  int normalized_frames = 0;
  StageStamp stamp;
};
StoredPrimitiveEmbedding read_primitive_embedding(const ArchiveReader& archive, const std::string& session);

/// Reads a stored vocabulary: embeddings, labels, primitives (exemplars with their
/// coordinates, vectors and durations, sample points, weights and durations), behaviors,
/// transitions and validity. The exemplar vectors come from the streams' normalized
/// datasets, so a sample's frames are `sample_trajectory(primitive, s)` (primitive_module.hpp).
/// Throws ArchiveError when absent or inconsistent, or when the streams were segmented again
/// since the vocabulary was derived (their segments no longer match).
StoredVocabulary read_vocabulary(const ArchiveReader& archive, const std::string& session);

/// The normalized_frames × dofs joint angles (degrees, `dof_names` order) of sample `sample`
/// of primitive `primitive` of a stored vocabulary. Throws std::out_of_range for indices
/// outside the vocabulary.
Eigen::MatrixXf sample_frames(const StoredVocabulary& stored, int primitive, int sample);

}  // namespace mv::io
