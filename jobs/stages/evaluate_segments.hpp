#pragma once
// The evaluate-segments stage: each labelled stream's stored segment boundaries against
// the boundaries of its labelled ranges (method-notes, Metrics), per stream, pooled per
// session and overall. Reads the archive only.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/eval/boundary_metrics.hpp"
#include "io/archive/archive.hpp"
#include "io/labels/labels_csv.hpp"

namespace mv::jobs {

struct EvaluateSegmentsOptions {
  /// Tolerance in frames (default 60 = 0.5 s at 120 Hz, method-notes); >= 0.
  std::int64_t tolerance_frames = 60;
  /// When set, the tolerance in seconds instead, converted per stream with its frame rate
  /// (rounded to the nearest frame); >= 0.
  std::optional<double> tolerance_s;

  /// Empty when valid, else "field = value; violated: condition".
  std::string Validate() const;
};

struct StreamEvaluation {
  std::string session;
  std::string stream;
  double fps = 0.0;
  std::int64_t tolerance_frames = 0;
  /// Motion frames [first_motion_frame, n_frames): what the boundaries are compared over.
  std::int64_t first_motion_frame = 0;
  std::int64_t n_frames = 0;
  /// Stream frames, increasing.
  std::vector<std::int64_t> detected;
  std::vector<std::int64_t> reference;
  BoundaryAgreement agreement;
};

struct SessionBoundaryEvaluation {
  std::string session;
  BoundaryAgreement agreement;
};

struct SegmentEvaluation {
  std::vector<StreamEvaluation> streams;
  /// Sessions with at least one evaluated stream, in archive order.
  std::vector<SessionBoundaryEvaluation> sessions;
  BoundaryAgreement overall;
  /// Labels keys that name no stream of the archive ("key: reason"), in file order.
  std::vector<std::string> unknown_keys;
  /// Labelled streams without a stored segmentation ("session/stream").
  std::vector<std::string> unsegmented;
};

/// Detected boundaries: the segment starts except the first, strictly inside (first, n).
std::vector<std::int64_t> detected_boundaries(const std::vector<std::int64_t>& segment_starts, std::int64_t first,
                                              std::int64_t n_frames);

/// Reference boundaries: every range start and end strictly inside (first, n), sorted,
/// duplicates (one range's end = the next one's start) once.
std::vector<std::int64_t> reference_boundaries(const std::vector<io::LabelRow>& rows, std::int64_t first,
                                               std::int64_t n_frames);

/// Evaluates every stream that has labels. Throws std::invalid_argument on invalid options.
SegmentEvaluation evaluate_segments(const io::ArchiveReader& archive, const io::LabelsFile& labels,
                                    const EvaluateSegmentsOptions& options);

}  // namespace mv::jobs
