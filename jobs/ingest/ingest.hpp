#pragma once
// The ingest stage: capture files (BVH, ASF/AMC) become streams of the archive.
//
// Files are hashed and parsed in parallel (TBB) a batch at a time; the archive is written
// on the calling thread in input order, so the same inputs give the same sessions and
// datasets for any thread count. Content already in the archive (same SHA-256, in any
// session) is skipped, so re-ingesting is idempotent; a file that does not parse is
// reported and left out while the others go in.

#include <cstdint>
#include <string>
#include <vector>

#include "io/archive/archive.hpp"

namespace mv::jobs {

struct IngestOptions {
  /// Files and directories. A directory means every *.bvh and *.amc below it, sorted by
  /// path. An explicit .asf is a skeleton, not a stream: it is noted and passed over.
  std::vector<std::string> inputs;
  /// Empty: each file is its own session, named by its file stem. Otherwise every file
  /// becomes a stream of one new session of this name, in file-name order.
  /// Ids that are taken get a suffix (`_2`, `_3`, ...): an existing session is never
  /// extended, so what later stages derived from it stays valid.
  std::string session;
  /// ASF skeleton for every AMC input. Empty: the single .asf beside each AMC file.
  std::string asf_path;
  /// Frame rate recorded for AMC streams, which carry none. Default: the CMU database's.
  double amc_fps = 120.0;
  /// Re-read content that is already in the archive and rewrite it where it is (same
  /// session, stream and order). Off: such files are reported and skipped.
  bool force = false;
  /// Written with every stream as tool_version ("motionvocab 0.1.0").
  std::string tool_version;
  /// Files parsed together; bounds memory to this many parsed takes. 0 = 2 per thread.
  int batch_files = 0;
  /// Commit after every finished session (and at the end). Off: the caller commits, as
  /// the pipeline does to batch several stages into one copy of the archive.
  bool commit = true;

  /// "" when valid, else "field = value; violated: condition".
  std::string Validate() const;
};

struct IngestSummary {
  /// Streams written, including those rewritten under `force`.
  int added = 0;
  /// Of `added`, streams that replaced identical content (`force`).
  int replaced = 0;
  /// Files whose content was already present.
  int skipped = 0;
  /// Files that did not parse (or could not be read).
  int rejected = 0;
  /// "file:line: reason" for every rejected file, in input order.
  std::vector<std::string> rejections;
  /// Frames in the streams written.
  std::int64_t frames_added = 0;
  /// Sessions created.
  int sessions_created = 0;
  /// The sessions that hold the inputs' content after the ingest (created now or already
  /// present), in input order, each once.
  std::vector<std::string> sessions;

  /// "4 added, 0 skipped (already present), 0 rejected".
  std::string BriefReport() const;
};

/// The files `inputs` stands for, in ingest order (see IngestOptions). Missing paths are
/// kept, so the caller reports them as rejected.
std::vector<std::string> expand_inputs(const IngestOptions& options);

/// Ingests into `archive`, committing after each finished session. Logs each file's
/// outcome (spdlog). Throws io::ArchiveError when the archive cannot be written.
IngestSummary run_ingest(const IngestOptions& options, io::ArchiveWriter& archive);

}  // namespace mv::jobs
