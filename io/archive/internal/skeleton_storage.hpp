#pragma once
// A Skeleton as plain datasets in one group, readable without this tool:
//   names [joint] · parents int32 [joint] (-1 = root) · offsets float64 [joint, xyz]
//   axis float64 [joint, row, column] · end_site float64 [joint, xyz] + has_end_site uint8
//   channel_types int8 [channel] (codes in its `codes` attribute) · first_channel and
//   channel_count int32 [joint] · attribute metres_per_unit when the source says.

#include <string>

#include "engine/skeleton/skeleton.hpp"
#include "io/archive/internal/hdf5_file.hpp"

namespace mv::io::internal {

void write_skeleton(Hdf5File& file, const std::string& group_path, const Skeleton& skeleton);

/// Reads and validates; throws ArchiveError when the group is inconsistent.
Skeleton read_skeleton(const Hdf5File& file, const std::string& group_path);

}  // namespace mv::io::internal
