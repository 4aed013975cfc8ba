#include "jobs/pipeline/pipeline.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <set>

#include "engine/parallel/thread_sanitizer.hpp"
#include "io/archive/sha256.hpp"
#include "jobs/pipeline/global_step.hpp"
#include "jobs/pipeline/session_steps.hpp"
#include "jobs/stages/global_derive_stage.hpp"

namespace mv::jobs {

namespace fs = std::filesystem;

namespace {

std::string utc_now(const char* format) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[40];
  std::strftime(text, sizeof(text), format, &utc);
  return text;
}

std::string host_name() {
  char name[256] = {};
  return gethostname(name, sizeof(name) - 1) == 0 ? std::string(name) : std::string();
}

/// Start time to the millisecond (ids sort as the runs started: runs on one archive never
/// overlap, its writer lock sees to that), then a short hash naming the run across archives.
std::string new_run_id(const std::string& config_hash) {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  const std::string salt =
      config_hash + host_name() + std::to_string(getpid()) + std::to_string(now.time_since_epoch().count());
  return utc_now("%Y%m%dT%H%M%S") + fmt::format(".{:03}Z-", ms) + io::sha256_hex(salt).substr(0, 8);
}

std::int64_t file_bytes(const std::string& path) {
  std::error_code error;
  const auto size = fs::file_size(path, error);
  return error ? 0 : static_cast<std::int64_t>(size);
}

}  // namespace

std::string run_archive_path(const io::Config& config) { return (fs::path(config.output) / "archive.h5").string(); }
std::string run_synth_directory(const io::Config& config) { return (fs::path(config.output) / "synth").string(); }
std::string run_report_directory(const io::Config& config) { return (fs::path(config.output) / "report").string(); }

PipelineResult run_pipeline(const io::Config& config, const PipelineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PipelineResult result;
  result.archive_path = options.archive_path.empty() ? run_archive_path(config) : options.archive_path;
  result.synth_directory = run_synth_directory(config);
  if (config.ingest.inputs.empty()) {
    throw std::invalid_argument("ingest.inputs: expected at least one file or directory (or --input), found none");
  }
  GroupedInputs grouped = group_inputs(config.ingest);
  if (!options.take_session.empty()) {
    if (options.take_session.size() != grouped.sessions.size()) {
      throw std::logic_error("run_pipeline: take_session does not match the config's sessions");
    }
    std::vector<SessionInputs> taken;
    for (std::size_t i = 0; i < grouped.sessions.size(); ++i) {
      if (options.take_session[i]) taken.push_back(std::move(grouped.sessions[i]));
    }
    grouped.sessions = std::move(taken);
  }

  io::RunRecord& record = result.record;
  record.config = io::config_yaml(config);
  record.config_hash = io::sha256_hex(record.config);
  record.config_source = options.config_source;
  record.overrides = options.overrides;
  record.tool_version = options.tool_version;
  record.threads =
      static_cast<std::int64_t>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  record.host = host_name();
  record.started = utc_now("%Y-%m-%dT%H:%M:%SZ");
  record.status = "running";
  record.run_id = new_run_id(record.config_hash);
  record.rejections = grouped.rejections;

  fs::create_directories(config.output);
  if (fs::path(result.archive_path).has_parent_path())
    fs::create_directories(fs::path(result.archive_path).parent_path());
  io::ArchiveWriter writer(result.archive_path, options.tool_version);
  SharedArchive archive(writer, options.commit_interval_s);
  archive.with([&](io::ArchiveWriter& w) { io::write_run_record(w, record); });
  archive.commit_now();
  spdlog::info("run {}: {} sessions from {} inputs into {}", record.run_id, grouped.sessions.size(),
               config.ingest.inputs.size(), result.archive_path);

  std::vector<SessionWork> works(grouped.sessions.size());
  std::int64_t total_bytes = 0;
  for (std::size_t i = 0; i < works.size(); ++i) {
    works[i].slot = i;
    works[i].inputs = grouped.sessions[i];
    works[i].run.session = grouped.sessions[i].session;
    for (const std::string& f : works[i].inputs.files) works[i].input_bytes += file_bytes(f);
    total_bytes += works[i].input_bytes;
  }
  Progress progress(static_cast<int>(works.size()), total_bytes, options.progress);
  const StepContext context{config, archive, result.synth_directory, options.tool_version, options.force};
  auto stop = [&] { return options.stop_requested && options.stop_requested(); };

  // Two groups of inputs can name the same archive session (identical files): the first
  // one to reach it does the work, the others are reported as duplicates.
  std::mutex claimed_mutex;
  std::set<std::string> claimed;

  using Slot = std::size_t;
  tbb::flow::graph graph;
  tbb::flow::queue_node<Slot> waiting(graph);
  tbb::flow::limiter_node<Slot> in_flight(graph, static_cast<std::size_t>(std::max(1, config.max_sessions_in_flight)));
  // Ingest is serial (it holds the archive throughout anyway) and takes sessions in input
  // order, so sessions are added to the archive in the same order at any thread count.
  auto step = [&](const char* name, void (*body)(const StepContext&, SessionWork&),
                  std::size_t concurrency = tbb::flow::unlimited) {
    return tbb::flow::function_node<Slot, Slot>(graph, concurrency, [&, name, body](Slot slot) {
      SessionWork& work = works[slot];
      const TaskCode task(&work, &work);  // handed from node to node inside libtbb
      if (work.halted) return slot;
      if (stop()) {
        mark_stopped(work);
        return slot;
      }
      progress.stage_started(slot, work.run.session, name);
      body(context, work);
      return slot;
    });
  };
  auto ingest = step("ingest", ingest_step, tbb::flow::serial);
  auto claim = tbb::flow::function_node<Slot, Slot>(graph, tbb::flow::unlimited, [&](Slot slot) {
    SessionWork& work = works[slot];
    const TaskCode task(&work, &work);  // handed from node to node inside libtbb
    if (work.halted || work.run.session.empty()) return slot;
    std::lock_guard<std::mutex> lock(claimed_mutex);
    if (!claimed.insert(work.run.session).second) {
      work.halted = true;
      work.run.stages[0].message =
          "the same content as another input group of this run: session '" + work.run.session + "'";
      spdlog::warn("{}: {}", work.inputs.files.front(), work.run.stages[0].message);
    }
    return slot;
  });
  auto segment = step("segment", segment_step);
  auto derive = step("derive", derive_step);
  auto synth = step("synth", synth_step);
  auto done = tbb::flow::function_node<Slot, tbb::flow::continue_msg>(graph, tbb::flow::serial, [&](Slot slot) {
    SessionWork& work = works[slot];
    const TaskCode task(&work, &work);  // handed from node to node inside libtbb
    progress.session_finished(slot, work.input_bytes, work.run.frames);
    return tbb::flow::continue_msg();
  });
  tbb::flow::make_edge(waiting, in_flight);
  tbb::flow::make_edge(in_flight, ingest);
  tbb::flow::make_edge(ingest, claim);
  tbb::flow::make_edge(claim, segment);
  tbb::flow::make_edge(segment, derive);
  tbb::flow::make_edge(derive, synth);
  tbb::flow::make_edge(synth, done);
  tbb::flow::make_edge(done, in_flight.decrementer());
  for (SessionWork& work : works) happens_before(&work);
  {
    const SchedulerCode scheduler;
    for (Slot slot = 0; slot < works.size(); ++slot) waiting.try_put(slot);
    graph.wait_for_all();
  }
  for (const SessionWork& work : works) happens_after(&work);
  progress.finish();

  // Provenance: sessions in input order, each archive session once.
  // Stopped: some session did not get through because of the request (a request that came
  // after the last stage changes nothing).
  for (const SessionWork& work : works) {
    for (const io::RunStage& s : work.run.stages) result.stopped = result.stopped || s.status == "stopped";
  }
  result.inputs_rejected = static_cast<int>(grouped.rejections.size());
  for (SessionWork& work : works) {
    result.inputs_rejected += static_cast<int>(work.rejections.size());
    record.rejections.insert(record.rejections.end(), work.rejections.begin(), work.rejections.end());
    for (const auto& [path, sha] : work.sources) {
      record.input_files.push_back(path);
      record.input_sha256.push_back(sha);
    }
    bool failed = false;
    for (const io::RunStage& s : work.run.stages) failed = failed || s.status == "failed";
    if (failed) ++result.sessions_failed;
    if (work.run.session.empty()) work.run.session = fs::path(work.inputs.files.front()).stem().string();
    record.sessions.push_back(work.run);
  }
  if (config.global.enabled && options.global) {
    io::RunSession global = archive.with(
        [&](io::ArchiveWriter& w) { return global_step(w, config, options.force, result.stopped || stop()); });
    const io::RunStage& derived = global.stages[2];
    if (derived.status == "failed") ++result.sessions_failed;
    result.stopped = result.stopped || derived.status == "stopped";
    record.sessions.push_back(std::move(global));
  }
  record.finished = utc_now("%Y-%m-%dT%H:%M:%SZ");
  record.status = result.stopped                                               ? "stopped"
                  : (result.inputs_rejected > 0 || result.sessions_failed > 0) ? "complete with rejected inputs"
                                                                               : "complete";
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  archive.with([&](io::ArchiveWriter& w) { io::write_run_record(w, record); });
  archive.commit_now();

  if (options.report && !result.stopped) {
    const auto report_start = std::chrono::steady_clock::now();
    result.report_error = options.report(result.archive_path, config.output);
    record.report_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - report_start).count();
    record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    archive.with([&](io::ArchiveWriter& w) { io::write_run_record(w, record); });
    archive.commit_now();
  }
  return result;
}

std::string session_table(const io::RunRecord& record) {
  std::string table = fmt::format("{:<24} {:>10} {:>9} {:>11} {:>10} {:>9}  {}\n", "session", "frames", "segments",
                                  "primitives", "behaviors", "time (s)", "status");
  std::int64_t frames = 0;
  int segments = 0, primitives = 0, behaviors = 0;
  double seconds = 0.0;
  for (const io::RunSession& s : record.sessions) {
    double t = 0.0;
    std::string status = "ok";
    for (const io::RunStage& stage : s.stages) {
      t += stage.seconds;
      if (stage.status == "failed")
        status = stage.stage + " failed: " + stage.message;
      else if (stage.status == "stopped" && status == "ok")
        status = "stopped before " + stage.stage;
      else if (stage.status == "not run" && status == "ok")
        status = stage.message.empty() ? "not run" : stage.message;
    }
    for (const io::RunStage& stage : s.stages) {  // e.g. a duplicate input, the global method
      if (status == "ok" && !stage.message.empty()) status = stage.message;
    }
    table += fmt::format("{:<24} {:>10} {:>9} {:>11} {:>10} {:>9.2f}  {}\n", s.session, s.frames, s.segments,
                         s.primitives, s.behaviors, t, status);
    seconds += t;
    if (s.session == kGlobalVocabulary) continue;  // its segments are the sessions' again
    frames += s.frames;
    segments += s.segments;
    primitives += s.primitives;
    behaviors += s.behaviors;
  }
  table += fmt::format("{:<24} {:>10} {:>9} {:>11} {:>10} {:>9.2f}  {} (wall {:.2f} s)\n", "total", frames, segments,
                       primitives, behaviors, seconds, record.status, record.wall_s);
  return table;
}

}  // namespace mv::jobs
