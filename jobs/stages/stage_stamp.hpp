#pragma once
// Resumable stages: a stage's outputs carry the hash of its parameters and of its inputs;
// a stage whose stamp matches what it would write now is skipped.

#include <string>
#include <vector>

#include "io/archive/segmentation_store.hpp"

namespace mv::jobs {

/// Stamp for `params_yaml` (canonical stage parameters) over `inputs` (hashes of what the
/// stage reads, in order).
io::StageStamp make_stamp(const std::string& params_yaml, const std::vector<std::string>& inputs);

/// Sessions to work on: `requested` (each must exist; throws UsageError naming the
/// missing one), or all sessions of the archive.
std::vector<std::string> select_sessions(const io::ArchiveReader& archive, const std::vector<std::string>& requested);

}  // namespace mv::jobs
