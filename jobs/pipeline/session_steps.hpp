#pragma once
// One session's way through the pipeline: each step reads what it needs from the shared
// archive, computes without holding it, and writes its complete result back. A step that
// meets bad input records the failure in the session's run entry; the next steps of that
// session are then not run, and the other sessions carry on.

#include <cstdint>
#include <string>
#include <vector>

#include "io/archive/run_store.hpp"
#include "io/config/config.hpp"
#include "jobs/ingest/session_grouping.hpp"
#include "jobs/pipeline/shared_archive.hpp"

namespace mv::jobs {

/// The stages a session goes through, in order (names as in provenance).
inline const std::vector<std::string> kSessionStages = {"ingest", "segment", "derive", "synth"};

/// A session of the run and what has happened to it so far.
struct SessionWork {
  std::size_t slot = 0;
  SessionInputs inputs;
  std::int64_t input_bytes = 0;
  /// Name, counts and per-stage outcomes (kSessionStages order) as provenance records them.
  io::RunSession run;
  /// "file:line: reason" for this session's files that were rejected.
  std::vector<std::string> rejections;
  /// (source path, SHA-256) of the session's streams, for provenance.
  std::vector<std::pair<std::string, std::string>> sources;
  /// Set when a step failed or the session duplicates an earlier one: later steps skip.
  bool halted = false;
};

/// What every step needs besides the session.
struct StepContext {
  const io::Config& config;
  SharedArchive& archive;
  std::string synth_directory;
  std::string tool_version;
  bool force = false;
};

void ingest_step(const StepContext& context, SessionWork& work);
void segment_step(const StepContext& context, SessionWork& work);
void derive_step(const StepContext& context, SessionWork& work);
void synth_step(const StepContext& context, SessionWork& work);

/// Marks the session's remaining stages "stopped" (the run was interrupted before them).
void mark_stopped(SessionWork& work);

}  // namespace mv::jobs
