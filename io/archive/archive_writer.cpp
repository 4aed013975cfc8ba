#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/internal/archive_format.hpp"
#include "io/archive/internal/file_ops.hpp"
#include "io/archive/internal/hdf5_file.hpp"
#include "io/archive/internal/skeleton_storage.hpp"

namespace mv::io {

namespace {

using internal::Hdf5File;

constexpr char kFrameUnits[] = "degrees (rotation channels), skeleton units (position channels)";

// Session and stream ids become HDF5 link names.
void check_name(const std::string& kind, const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) {
    throw std::invalid_argument(kind + " id '" + name + "' is not usable: expected a non-empty " +
                                "name without '/' that is not '.' or '..'");
  }
  // /vocab/_global is the vocabulary across all sessions.
  if (kind == "session" && name == "_global") {
    throw std::invalid_argument("session id '_global' is not usable: /vocab/_global holds the global vocabulary");
  }
}

// A programmer error in the caller, caught before anything is written.
void check_motion(const Motion& motion) {
  motion.skeleton.validate();
  const Eigen::Index channels = motion.skeleton.channel_count();
  if (motion.frames.cols() != channels) {
    throw std::invalid_argument("motion has " + std::to_string(motion.frames.cols()) +
                                " columns, expected the skeleton's " + std::to_string(channels));
  }
  if (!(motion.frame_time_s > 0.0) || !std::isfinite(motion.frame_time_s)) {
    throw std::invalid_argument("frame_time_s = " + std::to_string(motion.frame_time_s) +
                                "; violated: frame_time_s > 0");
  }
}

}  // namespace

ArchiveWriter::ArchiveWriter(const std::string& path, const std::string& tool_version)
    : ArchiveReader(path, nullptr),
      // Through symlinks: two spellings of one archive share one lock, and a commit
      // replaces the file a symlink points to, not the link.
      target_path_(std::filesystem::weakly_canonical(path).string()),
      partial_path_(target_path_ + ".partial"),
      tool_version_(tool_version) {
  lock_ = std::make_unique<internal::WriterLock>(target_path_ + ".lock", path);
  file();  // opens the committed archive and checks its format now, not at the first write
}

ArchiveWriter::~ArchiveWriter() { discard_partial(); }

void ArchiveWriter::discard_partial() const noexcept {
  file_.reset();  // closes; errors no longer matter
  if (writing_) std::remove(partial_path_.c_str());
  writing_ = false;
  dirty_ = false;
}

void ArchiveWriter::start_new_archive() const {
  // Written straight into the partial (a stale one is truncated); visible at commit.
  file_ = std::make_unique<Hdf5File>(partial_path_, path_, Hdf5File::Mode::kCreate);
  writing_ = true;
  dirty_ = true;
  try {
    file_->write_attribute<std::string>("/", "format", std::string(layout::kFormatName));
    file_->write_attribute<std::int64_t>("/", "format_version", layout::kFormatVersion);
    file_->write_attribute<std::string>("/", "created_by", tool_version_);
    file_->create_group(std::string(layout::kSessionsGroup));
  } catch (...) {
    discard_partial();
    throw;
  }
}

internal::Hdf5File& ArchiveWriter::file() const {
  if (file_) return *file_;
  if (!std::filesystem::exists(target_path_)) {
    start_new_archive();
    return *file_;
  }
  file_ = std::make_unique<Hdf5File>(target_path_, path_, Hdf5File::Mode::kRead);
  writing_ = false;
  try {
    internal::check_archive_format(*file_);
  } catch (...) {
    file_.reset();
    throw;
  }
  return *file_;
}

internal::Hdf5File& ArchiveWriter::writable() {
  Hdf5File& current = file();
  if (writing_) {
    dirty_ = true;
    return current;
  }
  file_.reset();    // the read-only view of the committed archive
  writing_ = true;  // from here on the partial is ours to remove
  try {
    internal::copy_file(target_path_, partial_path_, path_);
    file_ = std::make_unique<Hdf5File>(partial_path_, path_, Hdf5File::Mode::kWrite);
  } catch (...) {
    discard_partial();
    throw;
  }
  dirty_ = true;
  return *file_;
}

void ArchiveWriter::commit() {
  if (!dirty_) return;
  file_->close();
  file_.reset();
  internal::sync_file(partial_path_, path_);
  internal::rename_file(partial_path_, target_path_, path_);
  writing_ = false;  // the partial is the archive now: nothing to remove
  dirty_ = false;
  internal::sync_parent_directory(target_path_, path_);
}

// Every mutation runs through here: a failure part-way discards the whole uncommitted
// batch, so a later commit() can never publish a half-written group.
#define MV_MUTATE(statement) \
  try {                      \
    statement;               \
  } catch (...) {            \
    discard_partial();       \
    throw;                   \
  }

void ArchiveWriter::create_session(const std::string& name, const std::string& notes) {
  check_name("session", name);
  const std::string path = layout::session_path(name);
  if (exists(path)) throw ArchiveError(path_, path, "cannot create session: it exists already");
  MV_MUTATE({
    Hdf5File& f = writable();
    f.create_group(layout::streams_path(name));
    f.write_attribute<std::int64_t>(path, "n_streams", 0);
    f.write_attribute<std::string>(path, "notes", notes);
  })
}

void ArchiveWriter::add_stream(const std::string& session, const std::string& stream, const Motion& motion,
                               const StreamSource& source) {
  check_name("stream", stream);
  const std::string session_group = layout::session_path(session);
  if (!exists(session_group)) throw ArchiveError(path_, session_group, "cannot add stream: no such session");
  const std::string path = layout::stream_path(session, stream);
  if (exists(path)) throw ArchiveError(path_, path, "cannot add stream: it exists already");
  check_motion(motion);
  const std::int64_t order = read_attribute<std::int64_t>(session_group, "n_streams");
  MV_MUTATE({
    write_stream(session, stream, static_cast<int>(order), motion, source);
    writable().write_attribute<std::int64_t>(session_group, "n_streams", order + 1);
  })
}

void ArchiveWriter::copy_object_from(const ArchiveReader& source, const std::string& object_path) {
  if (!source.exists(object_path)) throw ArchiveError(source.path(), object_path, "cannot copy: no such object");
  MV_MUTATE({
    Hdf5File& f = writable();
    if (f.exists(object_path)) f.remove(object_path);
    f.copy_from(source.file(), object_path);
  })
}

void ArchiveWriter::replace_stream(const std::string& session, const std::string& stream, const Motion& motion,
                                   const StreamSource& source) {
  const std::string path = layout::stream_path(session, stream);
  if (!exists(path)) throw ArchiveError(path_, path, "cannot replace stream: no such stream");
  check_motion(motion);
  const std::int64_t order = read_attribute<std::int64_t>(path, "order");
  MV_MUTATE({
    writable().remove(path);
    write_stream(session, stream, static_cast<int>(order), motion, source);
  })
}

void ArchiveWriter::write_stream(const std::string& session, const std::string& stream, int order, const Motion& motion,
                                 const StreamSource& source) {
  const Eigen::Index channels = motion.skeleton.channel_count();
  Hdf5File& f = writable();
  const std::string path = layout::stream_path(session, stream);
  f.create_group(path);
  f.write_attribute<std::string>(path, "source_path", source.source_path);
  f.write_attribute<std::string>(path, "source_sha256", source.source_sha256);
  f.write_attribute<double>(path, "frame_time_s", motion.frame_time_s);
  f.write_attribute<std::int64_t>(path, "n_frames", motion.frames.rows());
  f.write_attribute<std::int64_t>(path, "n_channels", channels);
  f.write_attribute<std::string>(path, "ingested_at", source.ingested_at);
  f.write_attribute<std::int64_t>(path, "order", order);
  f.write_attribute<std::string>(path, "tool_version", source.tool_version);
  const std::vector<std::size_t> shape = {static_cast<std::size_t>(motion.frames.rows()),
                                          static_cast<std::size_t>(channels)};
  f.write_array<float>(path + "/frames", shape,
                       std::span<const float>(motion.frames.data(), static_cast<std::size_t>(motion.frames.size())),
                       ArrayOptions{.axes = "frame,channel", .units = kFrameUnits, .compress = true});
  f.write_strings(path + "/channels", motion.skeleton.channel_names(), "channel");
  internal::write_skeleton(f, path + "/skeleton", motion.skeleton);
}

void ArchiveWriter::check_new_dataset(const std::string& dataset_path) const {
  if (exists(dataset_path)) throw ArchiveError(path_, dataset_path, "cannot write: the dataset exists already");
}

void ArchiveWriter::create_group(const std::string& group_path) { MV_MUTATE(writable().create_group(group_path)) }

void ArchiveWriter::remove(const std::string& object_path) {
  if (!exists(object_path)) throw ArchiveError(path_, object_path, "cannot remove: no such object");
  MV_MUTATE(writable().remove(object_path))
}

template <ArchiveNumber T>
void ArchiveWriter::write_array(const std::string& dataset_path, const std::vector<std::size_t>& shape,
                                std::span<const T> values, const ArrayOptions& options) {
  check_new_dataset(dataset_path);
  std::size_t count = 1;
  for (std::size_t extent : shape) count *= extent;
  if (count != values.size()) {
    throw std::invalid_argument(dataset_path + ": shape holds " + std::to_string(count) + " values, got " +
                                std::to_string(values.size()));
  }
  MV_MUTATE(writable().write_array<T>(dataset_path, shape, values, options))
}

void ArchiveWriter::write_strings(const std::string& dataset_path, const std::vector<std::string>& values,
                                  const std::string& axes) {
  check_new_dataset(dataset_path);
  MV_MUTATE(writable().write_strings(dataset_path, values, axes))
}

template <ArchiveAttribute T>
void ArchiveWriter::write_attribute(const std::string& object_path, const std::string& name,
                                    const T& value){MV_MUTATE(writable().write_attribute<T>(object_path, name, value))}

#undef MV_MUTATE

#define MV_INSTANTIATE_ARRAY(T)                                                                                        \
  template void ArchiveWriter::write_array<T>(const std::string&, const std::vector<std::size_t>&, std::span<const T>, \
                                              const ArrayOptions&);
MV_INSTANTIATE_ARRAY(float) MV_INSTANTIATE_ARRAY(double) MV_INSTANTIATE_ARRAY(std::int8_t)
    MV_INSTANTIATE_ARRAY(std::uint8_t) MV_INSTANTIATE_ARRAY(std::int32_t) MV_INSTANTIATE_ARRAY(std::int64_t)
#undef MV_INSTANTIATE_ARRAY

        template void ArchiveWriter::write_attribute<std::string>(const std::string&, const std::string&,
                                                                  const std::string&);
template void ArchiveWriter::write_attribute<double>(const std::string&, const std::string&, const double&);
template void ArchiveWriter::write_attribute<std::int64_t>(const std::string&, const std::string&, const std::int64_t&);

}  // namespace mv::io
