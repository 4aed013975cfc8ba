#include "io/archive/segmentation_store.hpp"

#include <cstdint>

#include "io/archive/archive_layout.hpp"

namespace mv::io {

namespace {

std::string object(const std::string& session, const std::string& stream, const char* name) {
  return layout::stream_path(session, stream) + "/" + name;
}

}  // namespace

void write_stream_segmentation(ArchiveWriter& archive, const std::string& session, const std::string& stream,
                               const SessionSegmentation& segmentation, std::size_t stream_index,
                               const StageStamp& stamp) {
  const StreamSegmentation& s = segmentation.streams.at(stream_index);
  for (const char* name : {"segments", "segment_sources", "normalized", "dof_names"}) {
    if (archive.exists(object(session, stream, name))) archive.remove(object(session, stream, name));
  }
  const std::size_t n = s.segments.size();
  std::vector<std::int64_t> ranges;
  std::vector<std::int32_t> sources;
  for (const Segment& seg : s.segments) {
    ranges.push_back(seg.start);
    ranges.push_back(seg.end);
    sources.push_back(seg.sources);
  }
  const std::string segments = object(session, stream, "segments");
  archive.write_array<std::int64_t>(segments, {n, 2}, ranges,
                                    {"segment,bound", "frames (half-open [start, end))", false});
  archive.write_array<std::int32_t>(object(session, stream, "segment_sources"), {n}, sources,
                                    {"segment", "bit i = substructure i opened the segment", false});
  const std::size_t dofs = segmentation.dof_names.size();
  const std::size_t frames = dofs ? static_cast<std::size_t>(s.normalized.cols()) / dofs : 0;
  // Engine matrices are column-major; the dataset is row-major [segment, frame, dof].
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = s.normalized;
  archive.write_array<float>(object(session, stream, "normalized"), {n, frames, dofs},
                             std::span<const float>(rows.data(), static_cast<std::size_t>(rows.size())),
                             {"segment,frame,dof", "degrees", true});
  archive.write_strings(object(session, stream, "dof_names"), segmentation.dof_names, "dof");
  archive.write_attribute<std::string>(segments, "params", stamp.params);
  archive.write_attribute<std::string>(segments, "params_hash", stamp.params_hash);
  archive.write_attribute<std::string>(segments, "input_hash", stamp.input_hash);
  archive.write_attribute<std::string>(segments, "profile", segmentation.profile);
  std::string substructures;
  for (const std::string& name : segmentation.substructures) substructures += (substructures.empty() ? "" : ",") + name;
  archive.write_attribute<std::string>(segments, "substructures", substructures);
  archive.write_attribute<std::int64_t>(segments, "first_motion_frame", s.first_motion_frame);
  archive.write_attribute<double>(segments, "threshold_used", s.threshold_used);
}

bool has_stream_segmentation(const ArchiveReader& archive, const std::string& session, const std::string& stream) {
  return archive.exists(object(session, stream, "segments")) && archive.exists(object(session, stream, "normalized"));
}

StageStamp read_segmentation_stamp(const ArchiveReader& archive, const std::string& session,
                                   const std::string& stream) {
  StageStamp stamp;
  if (!has_stream_segmentation(archive, session, stream)) return stamp;
  const std::string segments = object(session, stream, "segments");
  stamp.params = archive.read_attribute<std::string>(segments, "params");
  stamp.params_hash = archive.read_attribute<std::string>(segments, "params_hash");
  stamp.input_hash = archive.read_attribute<std::string>(segments, "input_hash");
  return stamp;
}

StoredSegmentation read_stream_segmentation(const ArchiveReader& archive, const std::string& session,
                                            const std::string& stream) {
  StoredSegmentation out;
  out.stamp = read_segmentation_stamp(archive, session, stream);
  const std::string segments = object(session, stream, "segments");
  const ArrayData<std::int64_t> ranges = archive.read_array<std::int64_t>(segments);
  const ArrayData<std::int32_t> sources = archive.read_array<std::int32_t>(object(session, stream, "segment_sources"));
  const ArrayData<float> normalized = archive.read_array<float>(object(session, stream, "normalized"));
  const std::size_t n = ranges.shape.at(0);
  if (sources.values.size() != n || normalized.shape.size() != 3 || normalized.shape[0] != n) {
    throw ArchiveError(archive.path() + ": " + segments + ": segment datasets disagree in length");
  }
  for (std::size_t i = 0; i < n; ++i) {
    out.stream.segments.push_back(
        {static_cast<int>(ranges.values[2 * i]), static_cast<int>(ranges.values[2 * i + 1]), sources.values[i]});
  }
  const Eigen::Index cols = static_cast<Eigen::Index>(normalized.shape[1] * normalized.shape[2]);
  out.stream.normalized = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      normalized.values.data(), static_cast<Eigen::Index>(n), cols);
  out.stream.first_motion_frame =
      static_cast<int>(archive.read_attribute<std::int64_t>(segments, "first_motion_frame"));
  out.stream.threshold_used = archive.read_attribute<double>(segments, "threshold_used");
  out.profile = archive.read_attribute<std::string>(segments, "profile");
  out.dof_names = archive.read_strings(object(session, stream, "dof_names"));
  return out;
}

}  // namespace mv::io
