#pragma once
// How a config's inputs become sessions (ingest.grouping): one per file, one per
// directory, or one per value of a pattern's first group on the file stems.

#include <string>
#include <vector>

#include "io/config/config.hpp"

namespace mv::jobs {

/// The files of one session, in ingest order.
struct SessionInputs {
  /// The session's name; empty for per_file, where ingest names it by the file stem.
  std::string session;
  std::vector<std::string> files;
};

struct GroupedInputs {
  /// In order of each session's first file (files sorted by path within a directory).
  std::vector<SessionInputs> sessions;
  /// "file: reason" for inputs no session takes (a stem the pattern does not match).
  std::vector<std::string> rejections;
};

/// Expands `config.inputs` (directories: every *.bvh / *.amc below, sorted) and groups
/// the files. Throws std::invalid_argument for a session_pattern that is not a valid
/// ECMAScript regex with a capture group, naming the key.
GroupedInputs group_inputs(const io::IngestConfig& config);

}  // namespace mv::jobs
