#pragma once
// One open HDF5 file with typed reads and writes by absolute object path. Every failure
// throws ArchiveError naming the file (as the user knows it) and the object path.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "io/archive/archive.hpp"
#include "io/archive/internal/hdf5_handle.hpp"

namespace mv::io::internal {

class Hdf5File {
 public:
  enum class Mode { kRead, kWrite, kCreate };

  /// Opens (kRead, kWrite) or creates, truncating (kCreate), the file at `path`.
  /// `display_name` is what error messages call it: the archive, also while the partial
  /// copy is what is open.
  Hdf5File(const std::string& path, std::string display_name, Mode mode);

  /// Closes and flushes; throws when HDF5 reports a failure (or an object is still open).
  void close();
  const std::string& name() const { return display_name_; }

  bool exists(const std::string& object_path) const;
  std::vector<std::string> children(const std::string& group_path) const;

  template <ArchiveNumber T>
  ArrayData<T> read_array(const std::string& dataset_path) const;
  std::vector<std::string> read_strings(const std::string& dataset_path) const;
  bool has_attribute(const std::string& object_path, const std::string& name) const;
  template <ArchiveAttribute T>
  T read_attribute(const std::string& object_path, const std::string& name) const;

  void create_group(const std::string& group_path);
  void remove(const std::string& object_path);
  /// Copies the object at `object_path` of `source` (a group with everything below it, or
  /// a dataset, attributes included) to the same path here, creating missing parents.
  void copy_from(const Hdf5File& source, const std::string& object_path);
  template <ArchiveNumber T>
  void write_array(const std::string& dataset_path, const std::vector<std::size_t>& shape, std::span<const T> values,
                   const ArrayOptions& options);
  void write_strings(const std::string& dataset_path, const std::vector<std::string>& values, const std::string& axes);
  template <ArchiveAttribute T>
  void write_attribute(const std::string& object_path, const std::string& name, const T& value);

  /// Throws ArchiveError("<file>:<object>: <what> (HDF5: <error stack>)").
  [[noreturn]] void fail(const std::string& object_path, const std::string& what) const;

 private:
  Handle open_object(const std::string& object_path) const;
  Handle open_dataset(const std::string& dataset_path) const;
  void check_string_size(const std::string& object_path, const std::string& what, std::size_t count,
                         std::size_t width) const;

  std::string display_name_;
  Handle file_;
};

/// Chunk extent along the first axis for rows of `row_bytes` bytes: at most 1024 rows and
/// about 1 MiB per chunk, at least one row, never more than `rows`.
std::size_t chunk_rows(std::size_t rows, std::size_t row_bytes);

}  // namespace mv::io::internal
