#pragma once
// Full read of an archive, for `motionvocab inspect --verify`: every dataset is read in
// full through HDF5's filter pipeline, so a damaged chunk is found by its fletcher32
// checksum (or by deflate failing) and reported by dataset path, while the rest of the
// archive is still read.

#include <cstddef>
#include <string>
#include <vector>

namespace mv::io {

struct DamagedObject {
  /// HDF5 path inside the file ("/sessions/s/streams/t/frames").
  std::string path;
  /// What failed, with HDF5's error stack.
  std::string error;
};

struct ArchiveVerification {
  /// Datasets read in full without error.
  std::size_t datasets_ok = 0;
  /// Bytes of dataset values read (after decompression).
  std::size_t bytes_read = 0;
  /// Every object that could not be read, in link-name order.
  std::vector<DamagedObject> damaged;
};

/// Reads every dataset of the file at `path`. Throws ArchiveError only when the file
/// cannot be opened or its link structure cannot be walked at all.
ArchiveVerification verify_archive(const std::string& path);

}  // namespace mv::io
