#include "jobs/stages/evaluate_segments.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/archive/segmentation_store.hpp"

namespace mv::jobs {

std::string EvaluateSegmentsOptions::Validate() const {
  std::ostringstream why;
  if (tolerance_frames < 0) {
    why << "tolerance_frames = " << tolerance_frames << "; violated: tolerance_frames >= 0";
  } else if (tolerance_s && !(*tolerance_s >= 0)) {
    why << "tolerance_s = " << *tolerance_s << "; violated: tolerance_s >= 0";
  }
  return why.str();
}

std::vector<std::int64_t> detected_boundaries(const std::vector<std::int64_t>& segment_starts, std::int64_t first,
                                              std::int64_t n_frames) {
  std::set<std::int64_t> inside;
  for (std::size_t i = 1; i < segment_starts.size(); ++i) {
    if (segment_starts[i] > first && segment_starts[i] < n_frames) inside.insert(segment_starts[i]);
  }
  return {inside.begin(), inside.end()};
}

std::vector<std::int64_t> reference_boundaries(const std::vector<io::LabelRow>& rows, std::int64_t first,
                                               std::int64_t n_frames) {
  std::set<std::int64_t> inside;
  for (const io::LabelRow& row : rows) {
    for (const std::int64_t frame : {row.start_frame, row.end_frame}) {
      if (frame > first && frame < n_frames) inside.insert(frame);
    }
  }
  return {inside.begin(), inside.end()};
}

namespace {

std::vector<std::int64_t> shifted(const std::vector<std::int64_t>& frames, std::int64_t by) {
  std::vector<std::int64_t> out(frames.size());
  std::transform(frames.begin(), frames.end(), out.begin(), [by](std::int64_t f) { return f - by; });
  return out;
}

}  // namespace

SegmentEvaluation evaluate_segments(const io::ArchiveReader& archive, const io::LabelsFile& labels,
                                    const EvaluateSegmentsOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("EvaluateSegmentsOptions: " + why);
  }
  SegmentEvaluation result;
  const std::vector<io::SessionInfo> sessions = archive.sessions();

  // Which keys the archive knows: session/stream always, session alone when it has one stream.
  std::set<std::string> known, multi_stream_sessions;
  for (const io::SessionInfo& session : sessions) {
    for (const io::StreamInfo& stream : session.streams) known.insert(session.name + "/" + stream.name);
    if (session.streams.size() == 1) known.insert(session.name);
    if (session.streams.size() > 1) multi_stream_sessions.insert(session.name);
  }
  std::set<std::string> reported;
  for (const io::LabelRow& row : labels.rows) {
    if (known.count(row.stream_key) || !reported.insert(row.stream_key).second) continue;
    result.unknown_keys.push_back(row.stream_key + (multi_stream_sessions.count(row.stream_key)
                                                        ? ": session has several streams; name one as session/stream"
                                                        : ": no such stream in the archive"));
  }

  std::vector<BoundaryAgreement> all;
  for (const io::SessionInfo& session : sessions) {
    std::vector<BoundaryAgreement> parts;
    for (const io::StreamInfo& stream : session.streams) {
      const std::vector<io::LabelRow> rows =
          io::rows_for_stream(labels, session.name, stream.name, session.streams.size() == 1);
      if (rows.empty()) continue;
      if (!io::has_stream_segmentation(archive, session.name, stream.name)) {
        result.unsegmented.push_back(session.name + "/" + stream.name);
        continue;
      }
      const io::StoredSegmentation stored = io::read_stream_segmentation(archive, session.name, stream.name);
      StreamEvaluation e;
      e.session = session.name;
      e.stream = stream.name;
      e.fps = stream.frame_time_s > 0 ? 1.0 / stream.frame_time_s : 0.0;
      e.tolerance_frames = options.tolerance_s ? std::llround(*options.tolerance_s * e.fps) : options.tolerance_frames;
      e.first_motion_frame = stored.stream.first_motion_frame;
      e.n_frames = stream.n_frames;
      std::vector<std::int64_t> starts;
      for (const Segment& segment : stored.stream.segments) starts.push_back(segment.start);
      e.detected = detected_boundaries(starts, e.first_motion_frame, e.n_frames);
      e.reference = reference_boundaries(rows, e.first_motion_frame, e.n_frames);
      if (e.n_frames <= e.first_motion_frame) continue;  // no motion frames: nothing to compare
      // Compared over the motion frames only, so that chance recall counts only them.
      e.agreement =
          compare_boundaries(shifted(e.detected, e.first_motion_frame), shifted(e.reference, e.first_motion_frame),
                             e.n_frames - e.first_motion_frame, BoundaryMatchOptions{e.tolerance_frames});
      parts.push_back(e.agreement);
      all.push_back(e.agreement);
      result.streams.push_back(std::move(e));
    }
    if (!parts.empty()) result.sessions.push_back({session.name, pool_boundary_agreements(parts)});
  }
  result.overall = pool_boundary_agreements(all);
  return result;
}

}  // namespace mv::jobs
