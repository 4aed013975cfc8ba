#pragma once
// Provenance of `motionvocab run` under /runs/<run_id>: what was run (the effective config,
// its hash, the tool version, threads, the inputs and their hashes), when, and how long
// each session spent in each stage. Readable with h5py: attributes for the scalars, string
// datasets for the lists, a float64 [session, stage] matrix of wall times.

#include <string>
#include <vector>

#include "io/archive/archive.hpp"

namespace mv::io {

/// One stage of one session in a run.
struct RunStage {
  std::string stage;
  /// "done", "skipped" (up to date), "failed", "stopped" (run interrupted), "not run", or
  /// "n/a" (the stage does not apply: the global vocabulary's pseudo-session).
  std::string status;
  double seconds = 0.0;
  std::string message;
};

/// One session of a run.
struct RunSession {
  std::string session;
  std::int64_t frames = 0;
  int segments = 0;
  int primitives = 0;
  int behaviors = 0;
  std::vector<RunStage> stages;
};

struct RunRecord {
  std::string run_id;
  /// The effective config after defaults and --set overrides (canonical YAML).
  std::string config;
  std::string config_hash;
  /// Where the config came from (file path) and the overrides given on the command line.
  std::string config_source;
  std::vector<std::string> overrides;
  std::string tool_version;
  std::int64_t threads = 0;
  /// Processes of a distributed (MPI) run, 1 otherwise; `threads` is per process.
  std::int64_t ranks = 1;
  std::string host;
  /// ISO-8601 UTC.
  std::string started;
  std::string finished;
  /// "running" until the run ends (a record left "running" was interrupted), then
  /// "complete", "complete with rejected inputs" or "stopped".
  std::string status;
  std::vector<std::string> input_files;
  std::vector<std::string> input_sha256;
  /// Files no session took, with the reason ("file:line: reason").
  std::vector<std::string> rejections;
  std::vector<RunSession> sessions;
  /// Wall time of the whole run, and of the report stage (not per session).
  double wall_s = 0.0;
  double report_s = 0.0;
};

/// Writes (replacing) /runs/<record.run_id>; the caller commits.
void write_run_record(ArchiveWriter& archive, const RunRecord& record);

/// Every run recorded in the archive, oldest first.
std::vector<RunRecord> read_run_records(const ArchiveReader& archive);

}  // namespace mv::io
