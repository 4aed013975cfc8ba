#pragma once
// The segment stage: each session's streams are read from the archive, segmented (KCS,
// fixed or manual) and time-normalised, and written back per stream; one commit per
// session, so a session is either fully segmented in the archive or not at all.

#include <string>
#include <vector>

#include <cstdint>

#include "engine/segment/segmentation.hpp"
#include "engine/segment/skeleton_profile.hpp"
#include "io/archive/archive.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/config/config.hpp"

namespace mv::jobs {

/// What segmenting a session reads from the archive (the pipeline reads under the archive
/// lock, then computes without it).
struct SegmentInput {
  std::vector<Motion> motions;
  ResolvedProfile profile;
  /// Per stream, for the manual segmenter.
  std::vector<std::vector<Segment>> manual;
  std::int64_t frames() const;
};

/// Reads a session's streams, resolves its skeleton profile and the manual boundaries.
/// Throws std::invalid_argument (bad profile, labels, streams) naming the session.
SegmentInput read_segment_input(const io::ArchiveReader& archive, const std::string& session,
                                const io::SegmentConfig& config);

/// Segments one session in memory (no archive writes). Throws std::invalid_argument
/// (bad profile, labels, streams) with a message naming the session.
SessionSegmentation segment_one_session(const io::ArchiveReader& archive, const std::string& session,
                                        const io::SegmentConfig& config);

/// The stamp the segmentation of `session` would carry with these parameters.
io::StageStamp segment_stamp(const io::ArchiveReader& archive, const std::string& session, const io::Config& config);

/// True when every stream of `session` holds a segmentation with exactly `stamp`.
bool segmentation_is_current(const io::ArchiveReader& archive, const std::string& session, const io::StageStamp& stamp);

/// Writes a session's segmentation (all streams) into the writer; the caller commits.
void write_session_segmentation(io::ArchiveWriter& archive, const std::string& session,
                                const SessionSegmentation& segmentation, const io::StageStamp& stamp);

struct StageSummary {
  int done = 0;
  int skipped = 0;
  int failed = 0;
  /// "session: reason" for every failure.
  std::vector<std::string> failures;
  std::string BriefReport(const char* verb) const;
};

/// Runs the stage over `sessions` (empty = all), skipping current ones unless `force`.
StageSummary run_segment_stage(io::ArchiveWriter& archive, const io::Config& config,
                               const std::vector<std::string>& sessions, bool force);

}  // namespace mv::jobs
