#include "jobs/pipeline/session_steps.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "engine/vocab/vocabulary.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/segment_stage.hpp"
#include "jobs/stages/synth_stage.hpp"

namespace mv::jobs {

namespace {

io::RunStage& stage_entry(SessionWork& work, std::size_t index) {
  while (work.run.stages.size() <= index)
    work.run.stages.push_back({kSessionStages[work.run.stages.size()], "not run", 0.0, ""});
  return work.run.stages[index];
}

/// Times `body` (which returns "done" or "skipped") as stage `index` of the session; bad
/// input (std::invalid_argument, a parse error, a method that cannot proceed) fails the
/// session. Archive errors are not the session's fault: they end the run.
template <class Body>
void run_stage(SessionWork& work, std::size_t index, Body body) {
  io::RunStage& entry = stage_entry(work, index);
  if (work.halted) return;
  const auto start = std::chrono::steady_clock::now();
  try {
    entry.status = body();
  } catch (const io::ArchiveError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    entry.status = "failed";
    entry.message = e.what();
  } catch (const std::runtime_error& e) {  // parse errors and methods that cannot proceed
    entry.status = "failed";
    entry.message = e.what();
  }
  entry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (entry.status == "failed") {
    work.halted = true;
    spdlog::error("{}: {} failed: {}", work.run.session.empty() ? work.inputs.files.front() : work.run.session,
                  kSessionStages[index], entry.message);
  }
}

/// Segments stored for the session, from the segments datasets' extents alone (the
/// normalised segments, by far the larger part, are not read on a skipped stage).
int stored_segment_count(const io::ArchiveReader& archive, const std::string& session) {
  int count = 0;
  for (const io::StreamInfo& stream : archive.session(session).streams) {
    const std::string segments = io::layout::stream_path(session, stream.name) + "/segments";
    count += static_cast<int>(archive.read_array<std::int64_t>(segments).shape.at(0));
  }
  return count;
}

}  // namespace

void ingest_step(const StepContext& context, SessionWork& work) {
  run_stage(work, 0, [&]() -> std::string {
    IngestOptions options;
    options.inputs = work.inputs.files;
    options.session = work.inputs.session;
    options.asf_path = context.config.ingest.asf;
    options.amc_fps = context.config.ingest.amc_fps;
    options.tool_version = context.tool_version;
    options.commit = false;
    const IngestSummary summary = context.archive.with([&](io::ArchiveWriter& w) {
      IngestSummary s = run_ingest(options, w);
      if (!s.sessions.empty()) {
        for (const io::StreamInfo& stream : w.session(s.sessions.front()).streams) {
          work.run.frames += stream.n_frames;
          work.sources.emplace_back(stream.source.source_path, stream.source.source_sha256);
        }
      }
      return s;
    });
    work.rejections = summary.rejections;
    if (summary.sessions.empty()) {
      throw std::invalid_argument("no file of this session could be read: " +
                                  (summary.rejections.empty() ? std::string("no inputs") : summary.rejections.front()));
    }
    if (summary.sessions.size() > 1) {
      spdlog::warn("{}: its files are already spread over {} sessions of the archive; continuing with '{}'",
                   work.inputs.session, summary.sessions.size(), summary.sessions.front());
    }
    work.run.session = summary.sessions.front();
    return summary.added > 0 ? "done" : "skipped";
  });
}

void segment_step(const StepContext& context, SessionWork& work) {
  run_stage(work, 1, [&]() -> std::string {
    const std::string& session = work.run.session;
    const auto [stamp, current] = context.archive.with([&](io::ArchiveWriter& w) {
      const io::StageStamp s = segment_stamp(w, session, context.config);
      return std::pair{s, segmentation_is_current(w, session, s)};
    });
    if (current && !context.force) {
      work.run.segments = context.archive.with([&](io::ArchiveWriter& w) { return stored_segment_count(w, session); });
      return "skipped";
    }
    const SegmentInput input = context.archive.with(
        [&](io::ArchiveWriter& w) { return read_segment_input(w, session, context.config.segment); });
    const SessionSegmentation segmentation =
        segment_session(input.motions, input.profile, context.config.segment.options, input.manual);
    context.archive.with([&](io::ArchiveWriter& w) { write_session_segmentation(w, session, segmentation, stamp); });
    work.run.segments = 0;
    for (const StreamSegmentation& s : segmentation.streams) work.run.segments += static_cast<int>(s.segments.size());
    spdlog::info("{}: {} segments over {} streams (profile {})", session, work.run.segments,
                 segmentation.streams.size(), segmentation.profile);
    return "done";
  });
}

void derive_step(const StepContext& context, SessionWork& work) {
  run_stage(work, 2, [&]() -> std::string {
    const std::string& session = work.run.session;
    const auto [stamp, current] = context.archive.with([&](io::ArchiveWriter& w) {
      const io::StageStamp s = derive_stamp(w, session, context.config);
      const io::StageStamp stored = io::read_vocabulary_stamp(w, session);
      return std::pair{s, stored.params_hash == s.params_hash && stored.input_hash == s.input_hash};
    });
    if (current && !context.force) {
      context.archive.with([&](io::ArchiveWriter& w) {
        const std::string group = io::layout::vocab_path(session);
        work.run.primitives = static_cast<int>(w.read_attribute<std::int64_t>(group, "primitive_count"));
        work.run.behaviors = static_cast<int>(w.read_attribute<std::int64_t>(group, "behavior_count"));
      });
      return "skipped";
    }
    const DeriveInput input = context.archive.with([&](io::ArchiveWriter& w) { return derive_input(w, session); });
    const Vocabulary v = derive_vocabulary(input.segments, context.config.derive);
    for (const std::string& note : v.notes) spdlog::warn("{}: {}", session, note);
    const std::string summary = vocabulary_summary(session, v, input, context.config).dump();
    context.archive.with([&](io::ArchiveWriter& w) {
      io::write_vocabulary(w, session, v, input.origin, input.dof_names, input.segments.normalized_frames, stamp,
                           summary);
    });
    work.run.primitives = v.primitive_count;
    work.run.behaviors = v.behavior_count;
    spdlog::info("{}: {} segments -> {} primitives ({} singletons), {} behaviors", session, v.primitive_of.size(),
                 v.primitive_count, v.primitive_clustering.singleton_count(), v.behavior_count);
    return "done";
  });
}

void synth_step(const StepContext& context, SessionWork& work) {
  run_stage(work, 3, [&]() -> std::string {
    const std::string& session = work.run.session;
    // Synthesis is cheap next to reading the session's streams (for the mean pose), so
    // the whole step holds the archive.
    return context.archive.with([&](io::ArchiveWriter& w) -> std::string {
      const io::StageStamp stamp = synth_stamp(w, session, context.config);
      if (!context.force && synthesis_is_current(context.synth_directory, session, stamp)) return "skipped";
      const std::vector<SynthesizedFile> files =
          synthesize_session(w, session, context.config, context.synth_directory, stamp);
      spdlog::info("{}: {} synthesised streams under {}", session, files.size(),
                   (std::filesystem::path(context.synth_directory) / session).string());
      return "done";
    });
  });
}

void mark_stopped(SessionWork& work) {
  for (std::size_t i = 0; i < kSessionStages.size(); ++i) {
    io::RunStage& entry = stage_entry(work, i);
    if (entry.status == "not run" && !work.halted) entry.status = "stopped";
  }
  work.halted = true;
}

}  // namespace mv::jobs
