#include <algorithm>
#include <cstring>

#include "io/archive/archive.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/internal/archive_format.hpp"
#include "io/archive/internal/hdf5_file.hpp"
#include "io/archive/internal/skeleton_storage.hpp"

namespace mv::io {

namespace internal {

// Refuses files this code cannot read correctly: not ours, or written by another version.
// The version (a number) is read before `format`: a version-1 archive's strings are
// variable-length, which are not read at all (internal/fixed_strings.hpp).
void check_archive_format(const Hdf5File& file) {
  const std::string not_ours =
      "not a motionvocab archive (root attribute format is not \"" + std::string(layout::kFormatName) + "\")";
  if (!file.has_attribute("/", "format")) throw ArchiveError(file.name(), "", not_ours);
  const std::int64_t version =
      file.has_attribute("/", "format_version") ? file.read_attribute<std::int64_t>("/", "format_version") : 0;
  if (version == 1) {
    throw ArchiveError(file.name(), "",
                       "archive format_version 1 stores variable-length strings, which this motionvocab "
                       "no longer reads (HDF5 1.10 global-heap bugs); re-ingest the sources into a new "
                       "archive (format_version " +
                           std::to_string(layout::kFormatVersion) + ")");
  }
  if (file.read_attribute<std::string>("/", "format") != layout::kFormatName) {
    throw ArchiveError(file.name(), "", not_ours);
  }
  if (version != layout::kFormatVersion) {
    throw ArchiveError(file.name(), "",
                       "archive format_version " + std::to_string(version) + "; this motionvocab reads version " +
                           std::to_string(layout::kFormatVersion));
  }
}

}  // namespace internal

std::string StreamInfo::object_path() const { return layout::stream_path(session, name); }
std::string SessionInfo::object_path() const { return layout::session_path(name); }

ArchiveReader::ArchiveReader(const std::string& path) : path_(path) {
  file_ = std::make_unique<internal::Hdf5File>(path, path, internal::Hdf5File::Mode::kRead);
  internal::check_archive_format(*file_);
}

ArchiveReader::ArchiveReader(std::string path, std::nullptr_t) : path_(std::move(path)) {}

ArchiveReader::~ArchiveReader() = default;

internal::Hdf5File& ArchiveReader::file() const { return *file_; }

long ArchiveReader::format_version() const {
  return static_cast<long>(file().read_attribute<std::int64_t>("/", "format_version"));
}

std::string ArchiveReader::created_by() const { return file().read_attribute<std::string>("/", "created_by"); }

std::vector<std::string> ArchiveReader::session_names() const {
  const std::string sessions(layout::kSessionsGroup);
  if (!file().exists(sessions)) return {};
  return file().children(sessions);
}

std::vector<SessionInfo> ArchiveReader::sessions() const {
  std::vector<SessionInfo> result;
  for (const std::string& name : session_names()) result.push_back(session(name));
  return result;
}

SessionInfo ArchiveReader::session(const std::string& name) const {
  const std::string path = layout::session_path(name);
  internal::Hdf5File& f = file();
  if (!f.exists(path)) throw ArchiveError(f.name(), path, "no such session");
  SessionInfo info;
  info.name = name;
  info.notes = f.has_attribute(path, "notes") ? f.read_attribute<std::string>(path, "notes") : "";
  const std::string streams = layout::streams_path(name);
  if (f.exists(streams)) {
    for (const std::string& stream_name : f.children(streams)) {
      info.streams.push_back(stream(name, stream_name));
    }
  }
  std::stable_sort(info.streams.begin(), info.streams.end(),
                   [](const StreamInfo& a, const StreamInfo& b) { return a.order < b.order; });
  const auto declared = f.read_attribute<std::int64_t>(path, "n_streams");
  if (declared != static_cast<std::int64_t>(info.streams.size())) {
    throw ArchiveError(f.name(), path,
                       "n_streams = " + std::to_string(declared) + " but " + std::to_string(info.streams.size()) +
                           " streams are present");
  }
  return info;
}

StreamInfo ArchiveReader::stream(const std::string& session, const std::string& stream) const {
  const std::string path = layout::stream_path(session, stream);
  internal::Hdf5File& f = file();
  if (!f.exists(path)) throw ArchiveError(f.name(), path, "no such stream");
  StreamInfo info;
  info.session = session;
  info.name = stream;
  info.order = static_cast<int>(f.read_attribute<std::int64_t>(path, "order"));
  info.n_frames = f.read_attribute<std::int64_t>(path, "n_frames");
  info.n_channels = static_cast<int>(f.read_attribute<std::int64_t>(path, "n_channels"));
  info.frame_time_s = f.read_attribute<double>(path, "frame_time_s");
  info.source.source_path = f.read_attribute<std::string>(path, "source_path");
  info.source.source_sha256 = f.read_attribute<std::string>(path, "source_sha256");
  info.source.ingested_at = f.read_attribute<std::string>(path, "ingested_at");
  info.source.tool_version = f.read_attribute<std::string>(path, "tool_version");
  return info;
}

Motion ArchiveReader::read_motion(const std::string& session, const std::string& stream_name) const {
  const StreamInfo info = stream(session, stream_name);
  const std::string path = info.object_path();
  internal::Hdf5File& f = file();
  Motion motion;
  motion.skeleton = internal::read_skeleton(f, path + "/skeleton");
  motion.frame_time_s = info.frame_time_s;
  ArrayData<float> frames = f.read_array<float>(path + "/frames");
  const auto channels = static_cast<std::size_t>(motion.skeleton.channel_count());
  if (frames.shape.size() != 2 || frames.shape[0] != static_cast<std::size_t>(info.n_frames) ||
      frames.shape[1] != channels) {
    throw ArchiveError(f.name(), path + "/frames",
                       "expected shape [" + std::to_string(info.n_frames) + ", " + std::to_string(channels) +
                           "] (n_frames, skeleton channels)");
  }
  motion.frames.resize(static_cast<Eigen::Index>(frames.shape[0]), static_cast<Eigen::Index>(channels));
  if (!frames.values.empty()) {
    std::memcpy(motion.frames.data(), frames.values.data(), frames.values.size() * sizeof(float));
  }
  return motion;
}

bool ArchiveReader::exists(const std::string& object_path) const { return file().exists(object_path); }

std::vector<std::string> ArchiveReader::children(const std::string& group_path) const {
  return file().children(group_path);
}

template <ArchiveNumber T>
ArrayData<T> ArchiveReader::read_array(const std::string& dataset_path) const {
  return file().read_array<T>(dataset_path);
}

std::vector<std::string> ArchiveReader::read_strings(const std::string& dataset_path) const {
  return file().read_strings(dataset_path);
}

bool ArchiveReader::has_attribute(const std::string& object_path, const std::string& name) const {
  return file().has_attribute(object_path, name);
}

template <ArchiveAttribute T>
T ArchiveReader::read_attribute(const std::string& object_path, const std::string& name) const {
  return file().read_attribute<T>(object_path, name);
}

template ArrayData<float> ArchiveReader::read_array<float>(const std::string&) const;
template ArrayData<double> ArchiveReader::read_array<double>(const std::string&) const;
template ArrayData<std::int8_t> ArchiveReader::read_array<std::int8_t>(const std::string&) const;
template ArrayData<std::uint8_t> ArchiveReader::read_array<std::uint8_t>(const std::string&) const;
template ArrayData<std::int32_t> ArchiveReader::read_array<std::int32_t>(const std::string&) const;
template ArrayData<std::int64_t> ArchiveReader::read_array<std::int64_t>(const std::string&) const;
template std::string ArchiveReader::read_attribute<std::string>(const std::string&, const std::string&) const;
template double ArchiveReader::read_attribute<double>(const std::string&, const std::string&) const;
template std::int64_t ArchiveReader::read_attribute<std::int64_t>(const std::string&, const std::string&) const;

}  // namespace mv::io
