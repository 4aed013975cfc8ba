#pragma once
// The HDF5 archive: one file holding every session's streams and what later stages
// derived from them (layout: archive_layout.hpp and ARCHITECTURE.md).
//
// Crash safety by copy-on-write of the whole file. An ArchiveWriter never modifies the
// archive in place: it takes an exclusive lock on `<archive>.lock`, copies `<archive>` to
// `<archive>.partial` (copy_file_range: in-kernel, fast) the first time it writes, and
// writes there. commit() closes the partial, fsyncs it, renames it over `<archive>` and
// fsyncs the directory; the next write starts a new partial. Destroying a writer without
// commit removes the partial. So at every instant `<archive>` is the last committed file,
// complete and openable, and a process killed at any moment (SIGKILL included) loses only
// the uncommitted batch. A stale `.partial` left by a killed process is overwritten.
//
// Trade-off: every commit costs O(archive size) in copying and disk bandwidth, whatever
// the size of the change. Commit granularity is the caller's: ingest commits once per
// session. When archives grow to many GB, the alternative is in-file staging (write a
// group under a temporary name, flush, then H5Lmove), which HDF5 alone does not make
// crash-proof; revisit then.
//
// Readers take no lock: they see the last committed file (a rename never disturbs an
// open file). The library build is serial HDF5: use archive objects from one thread at a
// time (all of them, process-wide).

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/skeleton/skeleton.hpp"
#include "io/archive/archive_error.hpp"

namespace mv::io {

namespace internal {
class Hdf5File;
class WriterLock;
}  // namespace internal

/// Element types of numeric datasets the archive reads and writes.
template <class T>
concept ArchiveNumber = std::same_as<T, float> || std::same_as<T, double> || std::same_as<T, std::int8_t> ||
    std::same_as<T, std::uint8_t> || std::same_as<T, std::int32_t> || std::same_as<T, std::int64_t>;

/// Types of attribute values.
template <class T>
concept ArchiveAttribute = std::same_as<T, std::string> || std::same_as<T, double> || std::same_as<T, std::int64_t>;

/// A dataset's contents: row-major values and the extent of each axis.
template <ArchiveNumber T>
struct ArrayData {
  std::vector<std::size_t> shape;
  std::vector<T> values;
};

/// How a numeric dataset is stored.
struct ArrayOptions {
  /// Comma-separated names of the axes, stored as attribute `axes` ("segment,frame,dof").
  std::string axes;
  /// Units of the values, stored as attribute `units` when not empty.
  std::string units;
  /// Chunked (up to 1024 rows of the first axis, at most ~1 MiB a chunk) with
  /// shuffle + deflate(4) + fletcher32. Off for tiny arrays, where chunks only add overhead.
  bool compress = true;
};

/// Where a stream came from; written with it.
struct StreamSource {
  std::string source_path;
  /// Lower-case hex SHA-256 of the source file's bytes; the key of idempotent ingest.
  std::string source_sha256;
  /// ISO-8601 UTC time of ingest ("2024-05-01T12:00:00Z").
  std::string ingested_at;
  /// "motionvocab 0.1.0".
  std::string tool_version;
};

/// A stream's attributes (everything but its frames and skeleton).
struct StreamInfo {
  std::string session;
  std::string name;
  /// Position of the stream within its session, 0-based.
  int order = 0;
  std::int64_t n_frames = 0;
  int n_channels = 0;
  double frame_time_s = 0.0;
  StreamSource source;

  std::string object_path() const;
};

struct SessionInfo {
  std::string name;
  std::string notes;
  /// Streams by `order`.
  std::vector<StreamInfo> streams;

  std::string object_path() const;
};

/// Read-only view of a committed archive.
class ArchiveWriter;

class ArchiveReader {
 public:
  /// Opens `path` read-only; throws ArchiveError when it is missing, not HDF5, not a
  /// motionvocab archive, or of a newer format version.
  explicit ArchiveReader(const std::string& path);
  virtual ~ArchiveReader();
  ArchiveReader(const ArchiveReader&) = delete;
  ArchiveReader& operator=(const ArchiveReader&) = delete;

  const std::string& path() const { return path_; }
  long format_version() const;
  std::string created_by() const;

  /// Session names in the order they were added.
  std::vector<std::string> session_names() const;
  /// Every session with its streams, in order.
  std::vector<SessionInfo> sessions() const;
  SessionInfo session(const std::string& name) const;
  StreamInfo stream(const std::string& session, const std::string& stream) const;
  /// The stream's skeleton (axis, end sites, metres_per_unit, channel layout) and frames.
  Motion read_motion(const std::string& session, const std::string& stream) const;

  /// True when the object at `object_path` ("/vocab/s/embedding1") exists.
  bool exists(const std::string& object_path) const;
  /// Names of the members of a group, in creation order where the group tracks it.
  std::vector<std::string> children(const std::string& group_path) const;

  template <ArchiveNumber T>
  ArrayData<T> read_array(const std::string& dataset_path) const;
  std::vector<std::string> read_strings(const std::string& dataset_path) const;
  bool has_attribute(const std::string& object_path, const std::string& name) const;
  template <ArchiveAttribute T>
  T read_attribute(const std::string& object_path, const std::string& name) const;

 protected:
  friend class ArchiveWriter;  // copy_object_from reads another archive's file
  /// For ArchiveWriter, which opens its own file.
  explicit ArchiveReader(std::string path, std::nullptr_t);
  /// The open file reads go to. The writer's override may open one lazily.
  virtual internal::Hdf5File& file() const;

  std::string path_;
  mutable std::unique_ptr<internal::Hdf5File> file_;
};

/// Exclusive writer (see the header comment for how commits are made atomic). Reads
/// through the inherited ArchiveReader interface see the uncommitted state.
class ArchiveWriter : public ArchiveReader {
 public:
  /// Locks `path` for writing (throws ArchiveBusyError at once when another process or
  /// writer holds it). `tool_version` goes into `created_by` when the archive is new.
  ArchiveWriter(const std::string& path, const std::string& tool_version);
  /// Removes the uncommitted partial file, if any; the archive stays as last committed.
  ~ArchiveWriter() override;

  /// Creates /sessions/<name> with n_streams = 0. Throws ArchiveError when it exists.
  void create_session(const std::string& name, const std::string& notes = {});
  /// Appends a stream to an existing session (order = the session's n_streams).
  void add_stream(const std::string& session, const std::string& stream, const Motion& motion,
                  const StreamSource& source);
  /// Rewrites an existing stream in place, keeping its order.
  void replace_stream(const std::string& session, const std::string& stream, const Motion& motion,
                      const StreamSource& source);

  /// Creates a group and any missing parents; members keep creation order.
  void create_group(const std::string& group_path);
  /// Removes the link at `object_path` (a group with everything below it, or a dataset).
  void remove(const std::string& object_path);
  /// Copies `object_path` (a group with everything below it, or a dataset) from another
  /// archive to the same path here, replacing what is there: how part archives written by
  /// separate processes (MPI ranks) are merged.
  void copy_object_from(const ArchiveReader& source, const std::string& object_path);
  /// Writes a new dataset; `values.size()` must be the product of `shape`.
  ///
  /// Argument errors (an existing dataset or object) throw before anything changes; a
  /// failure while writing throws and discards every uncommitted write (the archive stays
  /// as last committed), so a half-written group can never be committed.
  template <ArchiveNumber T>
  void write_array(const std::string& dataset_path, const std::vector<std::size_t>& shape, std::span<const T> values,
                   const ArrayOptions& options);
  /// Writes a new 1-D UTF-8 string dataset.
  void write_strings(const std::string& dataset_path, const std::vector<std::string>& values, const std::string& axes);
  /// Creates or overwrites an attribute.
  template <ArchiveAttribute T>
  void write_attribute(const std::string& object_path, const std::string& name, const T& value);

  /// Makes every write since the last commit visible at once (see the header comment).
  /// A commit with nothing written is a no-op.
  void commit();
  /// True when there are writes that commit() would publish.
  bool has_uncommitted_changes() const { return dirty_; }

 private:
  internal::Hdf5File& file() const override;
  internal::Hdf5File& writable();
  void start_new_archive() const;
  void check_new_dataset(const std::string& dataset_path) const;
  void write_stream(const std::string& session, const std::string& stream, int order, const Motion& motion,
                    const StreamSource& source);
  void discard_partial() const noexcept;

  /// The archive with symlinks resolved: what is locked, copied and replaced.
  std::string target_path_;
  std::string partial_path_;
  std::string tool_version_;
  std::unique_ptr<internal::WriterLock> lock_;
  /// True while file_ is the partial, open for writing (false: the committed file, read-only).
  mutable bool writing_ = false;
  /// True when the partial holds writes the archive does not.
  mutable bool dirty_ = false;
};

}  // namespace mv::io
