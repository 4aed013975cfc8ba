#pragma once
// The check every open makes before trusting a file's layout.

#include "io/archive/internal/hdf5_file.hpp"

namespace mv::io::internal {

/// Throws ArchiveError unless the root says format="motionvocab-archive" with a
/// format_version this code reads.
void check_archive_format(const Hdf5File& file);

}  // namespace mv::io::internal
