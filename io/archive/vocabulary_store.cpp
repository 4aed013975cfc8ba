#include "io/archive/vocabulary_store.hpp"

#include <cstdint>

#include "io/archive/archive_layout.hpp"

namespace mv::io {

namespace {

using RowMajorD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMajorI = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <class Matrix>
void write_matrix(ArchiveWriter& archive, const std::string& path, const Matrix& m, const char* axes,
                  const char* units = "") {
  using T = typename Matrix::Scalar;
  const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = m;
  archive.write_array<T>(path, {static_cast<std::size_t>(rows.rows()), static_cast<std::size_t>(rows.cols())},
                         std::span<const T>(rows.data(), static_cast<std::size_t>(rows.size())), {axes, units, rows.size() > 4096});
}

template <class T>
void write_vector(ArchiveWriter& archive, const std::string& path, const std::vector<T>& v, const char* axes,
                  const char* units = "") {
  archive.write_array<T>(path, {v.size()}, v, {axes, units, v.size() > 4096});
}

template <class T>
Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> read_matrix(const ArchiveReader& archive, const std::string& path) {
  const ArrayData<T> data = archive.read_array<T>(path);
  if (data.shape.size() != 2) throw ArchiveError(archive.path() + ": " + path + ": expected a 2-D dataset");
  return Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      data.values.data(), static_cast<Eigen::Index>(data.shape[0]), static_cast<Eigen::Index>(data.shape[1]));
}

std::vector<int> to_int(const std::vector<std::int32_t>& v) { return {v.begin(), v.end()}; }

}  // namespace

void write_vocabulary(ArchiveWriter& archive, const std::string& session, const Vocabulary& v,
                      const SegmentOrigin& origin, const std::vector<std::string>& dof_names, int normalized_frames,
                      const StageStamp& stamp, const std::string& summary_json) {
  const std::string root = layout::vocab_path(session);
  if (archive.exists(root)) archive.remove(root);
  archive.create_group(root);
  const std::size_t n = v.primitive_of.size();
  std::vector<std::int32_t> stream_of(origin.stream_of.begin(), origin.stream_of.end());
  write_vector(archive, root + "/segment_stream", stream_of, "segment", "stream order within the session");
  std::vector<std::int64_t> ranges;
  for (std::size_t i = 0; i < n; ++i) {
    ranges.push_back(origin.start[i]);
    ranges.push_back(origin.end[i]);
  }
  archive.write_array<std::int64_t>(root + "/segment_range", {n, 2}, ranges, {"segment,bound", "frames (half-open)", false});
  write_matrix(archive, root + "/embedding1", v.embedding1, "segment,dimension");
  write_vector(archive, root + "/primitive_of", std::vector<std::int32_t>(v.primitive_of.begin(), v.primitive_of.end()), "segment");
  write_matrix(archive, root + "/embedding2", v.embedding2, "segment,dimension");
  write_vector(archive, root + "/behavior_of", std::vector<std::int32_t>(v.behavior_of.begin(), v.behavior_of.end()), "segment");

  // Samples of every primitive: [primitive, sample, frame, dof].
  const std::size_t p = v.primitives.size();
  const std::size_t samples = p ? static_cast<std::size_t>(v.primitives[0].samples.rows()) : 0;
  const std::size_t dofs = dof_names.size();
  std::vector<float> all_samples;
  std::vector<double> coordinates, durations;
  all_samples.reserve(p * samples * normalized_frames * dofs);
  for (const PrimitiveModule& m : v.primitives) {
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = m.samples;
    all_samples.insert(all_samples.end(), rows.data(), rows.data() + rows.size());
    const RowMajorD c = m.sample_coordinates;
    coordinates.insert(coordinates.end(), c.data(), c.data() + c.size());
    durations.insert(durations.end(), m.sample_durations_s.data(), m.sample_durations_s.data() + m.sample_durations_s.size());
  }
  archive.write_array<float>(root + "/samples", {p, samples, static_cast<std::size_t>(normalized_frames), dofs}, all_samples,
                             {"primitive,sample,frame,dof", "degrees", true});
  archive.write_array<double>(root + "/sample_coordinates", {p, samples, static_cast<std::size_t>(v.embedding1.cols())},
                              coordinates, {"primitive,sample,dimension", "", true});
  archive.write_array<double>(root + "/sample_durations", {p, samples}, durations, {"primitive,sample", "seconds", true});

  archive.create_group(root + "/behaviors");
  for (std::size_t b = 0; b < v.behaviors.size(); ++b) {
    const std::vector<int>& c = v.behaviors[b].components;
    archive.create_group(root + "/behaviors/" + std::to_string(b));
    write_vector(archive, root + "/behaviors/" + std::to_string(b) + "/components",
                 std::vector<std::int32_t>(c.begin(), c.end()), "component", "primitive");
  }
  write_matrix(archive, root + "/transition_counts", RowMajorI(v.transition_counts.cast<std::int32_t>()), "from,to");
  write_matrix(archive, root + "/transitions", v.transitions, "from,to", "probability");
  write_matrix(archive, root + "/valid", v.valid, "from,to", "1 = some sample of from ends within the hop of a sample of to");
  archive.write_strings(root + "/dof_names", dof_names, "dof");
  auto write_values = [&](const char* name, const Eigen::VectorXd& values, const char* axes) {
    write_vector(archive, root + "/" + name, std::vector<double>(values.data(), values.data() + values.size()), axes);
  };
  write_values("eigenvalues1", v.primitive_eigenvalues, "dimension");
  write_values("residual_variance1", v.primitive_residual_variance, "dimensions used");
  write_values("eigenvalues2", v.behavior_eigenvalues, "dimension");
  write_values("residual_variance2", v.behavior_residual_variance, "dimensions used");
  archive.write_attribute<std::string>(root, "params", stamp.params);
  archive.write_attribute<std::string>(root, "params_hash", stamp.params_hash);
  archive.write_attribute<std::string>(root, "input_hash", stamp.input_hash);
  archive.write_attribute<std::int64_t>(root, "normalized_frames", normalized_frames);
  archive.write_attribute<std::int64_t>(root, "primitive_count", v.primitive_count);
  archive.write_attribute<std::int64_t>(root, "behavior_count", v.behavior_count);
  archive.write_attribute<std::string>(root, "summary", summary_json);
}

bool has_vocabulary(const ArchiveReader& archive, const std::string& session) {
  return archive.exists(layout::vocab_path(session) + "/valid");
}

StageStamp read_vocabulary_stamp(const ArchiveReader& archive, const std::string& session) {
  StageStamp stamp;
  if (!has_vocabulary(archive, session)) return stamp;
  const std::string root = layout::vocab_path(session);
  stamp.params = archive.read_attribute<std::string>(root, "params");
  stamp.params_hash = archive.read_attribute<std::string>(root, "params_hash");
  stamp.input_hash = archive.read_attribute<std::string>(root, "input_hash");
  return stamp;
}

StoredVocabulary read_vocabulary(const ArchiveReader& archive, const std::string& session) {
  const std::string root = layout::vocab_path(session);
  if (!has_vocabulary(archive, session)) throw ArchiveError(archive.path() + ": no vocabulary for session '" + session + "' (run derive)");
  StoredVocabulary out;
  out.stamp = read_vocabulary_stamp(archive, session);
  out.normalized_frames = static_cast<int>(archive.read_attribute<std::int64_t>(root, "normalized_frames"));
  out.dof_names = archive.read_strings(root + "/dof_names");
  Vocabulary& v = out.vocabulary;
  out.origin.stream_of = to_int(archive.read_array<std::int32_t>(root + "/segment_stream").values);
  const std::vector<std::int64_t> ranges = archive.read_array<std::int64_t>(root + "/segment_range").values;
  for (std::size_t i = 0; i + 1 < ranges.size(); i += 2) {
    out.origin.start.push_back(ranges[i]);
    out.origin.end.push_back(ranges[i + 1]);
  }
  v.embedding1 = read_matrix<double>(archive, root + "/embedding1");
  v.embedding2 = read_matrix<double>(archive, root + "/embedding2");
  v.primitive_of = to_int(archive.read_array<std::int32_t>(root + "/primitive_of").values);
  v.behavior_of = to_int(archive.read_array<std::int32_t>(root + "/behavior_of").values);
  v.primitive_count = static_cast<int>(archive.read_attribute<std::int64_t>(root, "primitive_count"));
  v.behavior_count = static_cast<int>(archive.read_attribute<std::int64_t>(root, "behavior_count"));
  v.transition_counts = read_matrix<std::int32_t>(archive, root + "/transition_counts").cast<int>();
  v.transitions = read_matrix<double>(archive, root + "/transitions");
  v.valid = read_matrix<std::uint8_t>(archive, root + "/valid");

  const ArrayData<float> samples = archive.read_array<float>(root + "/samples");
  const ArrayData<double> coordinates = archive.read_array<double>(root + "/sample_coordinates");
  const ArrayData<double> durations = archive.read_array<double>(root + "/sample_durations");
  if (samples.shape.size() != 4 || static_cast<int>(samples.shape[0]) != v.primitive_count) {
    throw ArchiveError(archive.path() + ": " + root + "/samples: expected [primitive, sample, frame, dof] for " +
                       std::to_string(v.primitive_count) + " primitives");
  }
  const Eigen::Index per_sample = static_cast<Eigen::Index>(samples.shape[2] * samples.shape[3]);
  const Eigen::Index count = static_cast<Eigen::Index>(samples.shape[1]);
  const Eigen::Index dims = v.embedding1.cols();
  v.primitives.resize(v.primitive_count);
  for (int p = 0; p < v.primitive_count; ++p) {
    PrimitiveModule& m = v.primitives[p];
    m.samples = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        samples.values.data() + p * count * per_sample, count, per_sample);
    m.sample_coordinates = Eigen::Map<const RowMajorD>(coordinates.values.data() + p * count * dims, count, dims);
    m.sample_durations_s = Eigen::Map<const Eigen::VectorXd>(durations.values.data() + p * count, count);
  }
  for (std::size_t i = 0; i < v.primitive_of.size(); ++i) {
    PrimitiveModule& m = v.primitives.at(v.primitive_of[i]);
    m.exemplars.push_back(static_cast<int>(i));
  }
  for (PrimitiveModule& m : v.primitives) {
    m.exemplar_coordinates.resize(static_cast<Eigen::Index>(m.exemplars.size()), dims);
    for (std::size_t e = 0; e < m.exemplars.size(); ++e) m.exemplar_coordinates.row(e) = v.embedding1.row(m.exemplars[e]);
  }
  v.behaviors.resize(v.behavior_count);
  for (int b = 0; b < v.behavior_count; ++b) {
    v.behaviors[b].components =
        to_int(archive.read_array<std::int32_t>(root + "/behaviors/" + std::to_string(b) + "/components").values);
  }
  for (std::size_t i = 0; i < v.behavior_of.size(); ++i) v.behaviors.at(v.behavior_of[i]).segments.push_back(static_cast<int>(i));
  return out;
}

}  // namespace mv::io
