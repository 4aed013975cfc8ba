#pragma once
// `motionvocab run`: ingest → segment → derive → synth for every session a config names,
// then the report, as one TBB flow graph. A session moves through its stages in order;
// independent sessions run concurrently, at most `max_sessions_in_flight` at once, so
// memory is bounded by that many sessions however large the archive.
//
// Every stage is skipped when its stored stamp (hash of its parameters and inputs) is
// current, so rerunning the same command after a kill finishes the work and gives the same
// results; --force recomputes segment, derive and synth. The run's provenance goes to
// /runs/<run_id> in the archive (io/archive/run_store.hpp).

#include <functional>
#include <string>
#include <vector>

#include "io/archive/run_store.hpp"
#include "io/config/config.hpp"
#include "jobs/pipeline/progress.hpp"

namespace mv::jobs {

struct PipelineOptions {
  /// Recompute segment, derive and synth even when their stamps are current.
  bool force = false;
  /// Seconds between commits of finished work (each commit copies the archive).
  double commit_interval_s = 5.0;
  ProgressOptions progress;
  /// Recorded in provenance: the config file (empty: defaults) and the --set overrides.
  std::string config_source;
  std::vector<std::string> overrides;
  /// "motionvocab 0.1.0".
  std::string tool_version;
  /// Polled before every stage; when it returns true no new stage starts, finished work is
  /// committed and the run ends with `stopped`.
  std::function<bool()> stop_requested;
  /// The archive to write; empty: run_archive_path(config). A distributed run gives each
  /// rank its own part archive.
  std::string archive_path;
  /// Which of the config's sessions (in input order) this process takes; empty: all.
  std::vector<bool> take_session;
  /// Derive the global vocabulary at the end when config.global.enabled (a distributed
  /// run's ranks do not: the root derives it after merging their parts).
  bool global = true;
  /// The last stage: given the committed archive's path and the output directory.
  /// Returns an error message, empty on success. Null: no report.
  std::function<std::string(const std::string& archive, const std::string& output)> report;
};

struct PipelineResult {
  io::RunRecord record;
  std::string archive_path;
  std::string synth_directory;
  /// Input files rejected (unreadable, unparsable, or taken by no session).
  int inputs_rejected = 0;
  /// Sessions where a stage failed.
  int sessions_failed = 0;
  bool stopped = false;
  /// Empty when the report stage succeeded or was not asked for.
  std::string report_error;
};

/// The archive, synthesised motion and report of a config: `<output>/archive.h5`,
/// `<output>/synth/`, `<output>/report/`.
std::string run_archive_path(const io::Config& config);
std::string run_synth_directory(const io::Config& config);
std::string run_report_directory(const io::Config& config);

/// Runs the whole pipeline. Throws io::ArchiveError when the archive cannot be opened or
/// written (ArchiveBusyError when another process holds it) and std::invalid_argument for a
/// config the stages cannot use (e.g. a session_pattern without a group); a session whose
/// input is bad is reported in the result while the others complete.
PipelineResult run_pipeline(const io::Config& config, const PipelineOptions& options);

/// The final table: one row per session (frames, segments, primitives, behaviors, time,
/// status), then totals.
std::string session_table(const io::RunRecord& record);

}  // namespace mv::jobs
