#include "jobs/stages/segment_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "engine/segment/skeleton_profile.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/archive/sha256.hpp"
#include "io/config/profiles.hpp"
#include "io/labels/labels_csv.hpp"
#include "io/motion/parse_error.hpp"
#include "jobs/signals/stop_request.hpp"
#include "jobs/stages/stage_stamp.hpp"

namespace mv::jobs {

std::string StageSummary::BriefReport(const char* verb) const {
  return std::to_string(done) + " " + verb + ", " + std::to_string(skipped) + " skipped (up to date), " +
         std::to_string(failed) + " failed";
}

namespace {

std::vector<Segment> manual_segments(const io::LabelsFile& labels, const std::string& session,
                                     const std::string& stream, bool single) {
  std::vector<Segment> segments;
  for (const io::LabelRow& row : io::rows_for_stream(labels, session, stream, single)) {
    segments.push_back({static_cast<int>(row.start_frame), static_cast<int>(row.end_frame), 0});
  }
  if (segments.empty()) {
    throw std::invalid_argument("manual labels have no rows for stream '" + session + "/" + stream + "'" +
                                (single ? " (or '" + session + "')" : std::string()));
  }
  return segments;
}

}  // namespace

std::int64_t SegmentInput::frames() const {
  std::int64_t total = 0;
  for (const Motion& m : motions) total += m.frame_count();
  return total;
}

SegmentInput read_segment_input(const io::ArchiveReader& archive, const std::string& session,
                                const io::SegmentConfig& config) {
  const io::SessionInfo info = archive.session(session);
  SegmentInput input;
  for (const io::StreamInfo& stream : info.streams) input.motions.push_back(archive.read_motion(session, stream.name));
  if (input.motions.empty()) throw std::invalid_argument("session '" + session + "' has no streams");
  input.profile = resolve_profile(input.motions[0].skeleton, io::load_profiles(config.profiles));
  spdlog::debug("{}: skeleton profile '{}'", session, input.profile.name);
  if (config.options.method == SegmenterKind::kManual) {
    if (config.manual_labels.empty())
      throw std::invalid_argument("segment.method is manual but segment.manual_labels is empty");
    const io::LabelsFile labels = io::read_labels_csv(config.manual_labels);
    for (const io::StreamInfo& stream : info.streams) {
      input.manual.push_back(manual_segments(labels, session, stream.name, info.streams.size() == 1));
    }
  }
  return input;
}

SessionSegmentation segment_one_session(const io::ArchiveReader& archive, const std::string& session,
                                        const io::SegmentConfig& config) {
  const SegmentInput input = read_segment_input(archive, session, config);
  return segment_session(input.motions, input.profile, config.options, input.manual);
}

io::StageStamp segment_stamp(const io::ArchiveReader& archive, const std::string& session, const io::Config& config) {
  std::vector<std::string> inputs;
  for (const io::StreamInfo& stream : archive.session(session).streams) inputs.push_back(stream.source.source_sha256);
  std::string params = io::stage_parameters_yaml(config, "segment");
  if (config.segment.options.method == SegmenterKind::kManual && !config.segment.manual_labels.empty()) {
    inputs.push_back(io::sha256_file(config.segment.manual_labels));
  }
  return make_stamp(params, inputs);
}

bool segmentation_is_current(const io::ArchiveReader& archive, const std::string& session,
                             const io::StageStamp& stamp) {
  for (const io::StreamInfo& stream : archive.session(session).streams) {
    const io::StageStamp stored = io::read_segmentation_stamp(archive, session, stream.name);
    if (stored.params_hash != stamp.params_hash || stored.input_hash != stamp.input_hash) return false;
  }
  return true;
}

void write_session_segmentation(io::ArchiveWriter& archive, const std::string& session,
                                const SessionSegmentation& segmentation, const io::StageStamp& stamp) {
  const io::SessionInfo info = archive.session(session);
  for (std::size_t i = 0; i < info.streams.size(); ++i) {
    io::write_stream_segmentation(archive, session, info.streams[i].name, segmentation, i, stamp);
  }
}

StageSummary run_segment_stage(io::ArchiveWriter& archive, const io::Config& config,
                               const std::vector<std::string>& sessions, bool force) {
  StageSummary summary;
  for (const std::string& session : select_sessions(archive, sessions)) {
    throw_if_stop_requested();  // between sessions: earlier ones are committed
    const io::StageStamp stamp = segment_stamp(archive, session, config);
    if (!force && segmentation_is_current(archive, session, stamp)) {
      ++summary.skipped;
      spdlog::info("{}: segmentation up to date, skipped (--force recomputes)", session);
      continue;
    }
    try {
      const SessionSegmentation segmentation = segment_one_session(archive, session, config.segment);
      write_session_segmentation(archive, session, segmentation, stamp);
      archive.commit();
      std::size_t segments = 0;
      for (const StreamSegmentation& s : segmentation.streams) segments += s.segments.size();
      spdlog::info("{}: {} segments over {} streams, {} DOFs (profile {})", session, segments,
                   segmentation.streams.size(), segmentation.dof_names.size(), segmentation.profile);
      ++summary.done;
    } catch (const std::invalid_argument& e) {
      ++summary.failed;
      summary.failures.push_back(session + ": " + e.what());
      spdlog::error("{}: not segmented: {}", session, e.what());
    } catch (const io::ParseError& e) {
      ++summary.failed;
      summary.failures.push_back(session + ": " + e.what());
      spdlog::error("{}: not segmented: {}", session, e.what());
    }
  }
  return summary;
}

}  // namespace mv::jobs
