#pragma once
// A stream's segmentation in the archive: .../streams/<t>/segments (half-open frame
// ranges), segment_sources (which substructures opened each segment), normalized
// [segment, frame, dof] and dof_names, with the parameters and input they came from.

#include <string>
#include <vector>

#include "engine/segment/segmentation.hpp"
#include "io/archive/archive.hpp"

namespace mv::io {

/// What produced a stored segmentation: compared by hash to decide whether to rerun.
struct StageStamp {
  /// Canonical YAML of the stage's parameters.
  std::string params;
  std::string params_hash;
  /// Hash of the stage's inputs (source content, earlier stages' stamps).
  std::string input_hash;
};

struct StoredSegmentation {
  StreamSegmentation stream;
  std::vector<std::string> dof_names;
  std::string profile;
  StageStamp stamp;
};

/// Writes (replacing any earlier) segmentation datasets of one stream.
void write_stream_segmentation(ArchiveWriter& archive, const std::string& session, const std::string& stream,
                               const SessionSegmentation& segmentation, std::size_t stream_index,
                               const StageStamp& stamp);

/// True when the stream has a segmentation.
bool has_stream_segmentation(const ArchiveReader& archive, const std::string& session, const std::string& stream);

/// The stamp of a stored segmentation (empty strings when there is none).
StageStamp read_segmentation_stamp(const ArchiveReader& archive, const std::string& session, const std::string& stream);

/// Reads a stored segmentation (throws ArchiveError when absent).
StoredSegmentation read_stream_segmentation(const ArchiveReader& archive, const std::string& session,
                                            const std::string& stream);

}  // namespace mv::io
