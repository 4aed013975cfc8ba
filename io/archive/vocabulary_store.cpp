#include "io/archive/vocabulary_store.hpp"

#include <cstdint>
#include <stdexcept>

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
                         std::span<const T>(rows.data(), static_cast<std::size_t>(rows.size())),
                         {axes, units, rows.size() > 4096});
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

struct ExemplarVectors {
  Eigen::MatrixXf values;  // one row per segment of the session, frame-major
  std::vector<double> durations_s;
};

// The segment vectors a vocabulary was derived from, from the streams' normalized datasets
// (they are not copied under /vocab). The streams must still hold the segmentation the
// vocabulary came from: the same frame ranges and DOFs.
ExemplarVectors read_exemplar_vectors(const ArchiveReader& archive, const std::string& session,
                                      const SegmentOrigin& origin, const std::vector<std::string>& dof_names,
                                      int normalized_frames) {
  const SessionInfo info = archive.session(session);
  ExemplarVectors out;
  const Eigen::Index cols = static_cast<Eigen::Index>(dof_names.size()) * normalized_frames;
  out.values.resize(static_cast<Eigen::Index>(origin.stream_of.size()), cols);
  out.durations_s.resize(origin.stream_of.size());
  std::size_t next = 0;
  const std::string stale = archive.path() + ": vocabulary of session '" + session + "' ";
  for (std::size_t t = 0; t < info.streams.size(); ++t) {
    if (next < origin.stream_of.size() && origin.stream_of[next] != static_cast<int>(t)) continue;
    if (!has_stream_segmentation(archive, session, info.streams[t].name)) {
      throw ArchiveError(stale + "needs the segments of stream '" + info.streams[t].name +
                         "', which has none (run segment and derive)");
    }
    const StoredSegmentation stored = read_stream_segmentation(archive, session, info.streams[t].name);
    const StreamSegmentation& s = stored.stream;
    for (std::size_t j = 0; j < s.segments.size(); ++j, ++next) {
      if (stored.dof_names != dof_names || s.normalized.cols() != cols || next >= origin.stream_of.size() ||
          origin.stream_of[next] != static_cast<int>(t) || origin.start[next] != s.segments[j].start ||
          origin.end[next] != s.segments[j].end) {
        throw ArchiveError(stale + "was derived from another segmentation of stream '" + info.streams[t].name +
                           "' than the one stored now (run derive again)");
      }
      out.values.row(static_cast<Eigen::Index>(next)) = s.normalized.row(static_cast<Eigen::Index>(j));
      out.durations_s[next] = s.segments[j].length() * info.streams[t].frame_time_s;
    }
  }
  if (next != origin.stream_of.size()) {
    throw ArchiveError(stale + "has " + std::to_string(origin.stream_of.size()) + " segments; its streams now hold " +
                       std::to_string(next) + " (run derive again)");
  }
  return out;
}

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
  archive.write_array<std::int64_t>(root + "/segment_range", {n, 2}, ranges,
                                    {"segment,bound", "frames (half-open)", false});
  write_matrix(archive, root + "/embedding1", v.embedding1, "segment,dimension");
  write_vector(archive, root + "/primitive_of", std::vector<std::int32_t>(v.primitive_of.begin(), v.primitive_of.end()),
               "segment");
  write_matrix(archive, root + "/embedding2", v.embedding2, "segment,dimension");
  write_vector(archive, root + "/behavior_of", std::vector<std::int32_t>(v.behavior_of.begin(), v.behavior_of.end()),
               "segment");

  // Samples of every primitive as sample points and Shepard weights, never as trajectories
  // (archive_layout.hpp): sample s of primitive p is sum over p's segments i of
  // sample_weights[i, s] * normalized[i].
  const std::size_t p = v.primitives.size();
  const std::size_t samples = p ? static_cast<std::size_t>(v.primitives[0].sample_count()) : 0;
  std::vector<double> coordinates, durations;
  std::vector<double> weights(n * samples, 0.0);
  for (const PrimitiveModule& m : v.primitives) {
    if (static_cast<std::size_t>(m.sample_count()) != samples ||
        m.sample_weights.cols() != static_cast<Eigen::Index>(m.exemplars.size())) {
      throw std::invalid_argument(
          "write_vocabulary: primitives differ in sample count or weights do not match exemplars");
    }
    const RowMajorD c = m.sample_coordinates;
    coordinates.insert(coordinates.end(), c.data(), c.data() + c.size());
    durations.insert(durations.end(), m.sample_durations_s.data(),
                     m.sample_durations_s.data() + m.sample_durations_s.size());
    for (std::size_t e = 0; e < m.exemplars.size(); ++e) {
      for (std::size_t s = 0; s < samples; ++s) {
        weights[static_cast<std::size_t>(m.exemplars[e]) * samples + s] =
            m.sample_weights(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(e));
      }
    }
  }
  archive.write_array<double>(
      root + "/sample_weights", {n, samples}, weights,
      {"segment,sample", "Shepard weight of the segment in that sample of its primitive", n * samples > 4096});
  archive.write_array<double>(root + "/sample_coordinates", {p, samples, static_cast<std::size_t>(v.embedding1.cols())},
                              coordinates, {"primitive,sample,dimension", "", coordinates.size() > 4096});
  archive.write_array<double>(root + "/sample_durations", {p, samples}, durations,
                              {"primitive,sample", "seconds", durations.size() > 4096});
  archive.write_attribute<std::int64_t>(root, "samples_per_primitive", static_cast<std::int64_t>(samples));

  archive.create_group(root + "/behaviors");
  for (std::size_t b = 0; b < v.behaviors.size(); ++b) {
    const std::vector<int>& c = v.behaviors[b].components;
    archive.create_group(root + "/behaviors/" + std::to_string(b));
    write_vector(archive, root + "/behaviors/" + std::to_string(b) + "/components",
                 std::vector<std::int32_t>(c.begin(), c.end()), "component", "primitive");
  }
  write_matrix(archive, root + "/transition_counts", RowMajorI(v.transition_counts.cast<std::int32_t>()), "from,to");
  write_matrix(archive, root + "/transitions", v.transitions, "from,to", "probability");
  write_matrix(archive, root + "/valid", v.valid, "from,to",
               "1 = some sample of from ends within the hop of a sample of to");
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
  // sample_weights: a vocabulary of the earlier layout (whole samples) counts as absent, so
  // derive recomputes it instead of skipping it.
  const std::string root = layout::vocab_path(session);
  return archive.exists(root + "/valid") && archive.exists(root + "/sample_weights");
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

StoredPrimitiveEmbedding read_primitive_embedding(const ArchiveReader& archive, const std::string& session) {
  const std::string root = layout::vocab_path(session);
  if (!has_vocabulary(archive, session))
    throw ArchiveError(archive.path() + ": no vocabulary for session '" + session + "' (run derive)");
  StoredPrimitiveEmbedding out;
  out.stamp = read_vocabulary_stamp(archive, session);
  out.normalized_frames = static_cast<int>(archive.read_attribute<std::int64_t>(root, "normalized_frames"));
  out.dof_names = archive.read_strings(root + "/dof_names");
  out.origin.stream_of = to_int(archive.read_array<std::int32_t>(root + "/segment_stream").values);
  const std::vector<std::int64_t> ranges = archive.read_array<std::int64_t>(root + "/segment_range").values;
  for (std::size_t i = 0; i + 1 < ranges.size(); i += 2) {
    out.origin.start.push_back(ranges[i]);
    out.origin.end.push_back(ranges[i + 1]);
  }
  out.embedding = read_matrix<double>(archive, root + "/embedding1");
  out.primitive_of = to_int(archive.read_array<std::int32_t>(root + "/primitive_of").values);
  out.primitive_count = static_cast<int>(archive.read_attribute<std::int64_t>(root, "primitive_count"));
  return out;
}

StoredVocabulary read_vocabulary(const ArchiveReader& archive, const std::string& session) {
  const std::string root = layout::vocab_path(session);
  StoredPrimitiveEmbedding first = read_primitive_embedding(archive, session);
  StoredVocabulary out;
  out.stamp = std::move(first.stamp);
  out.normalized_frames = first.normalized_frames;
  out.dof_names = std::move(first.dof_names);
  out.origin = std::move(first.origin);
  Vocabulary& v = out.vocabulary;
  v.embedding1 = std::move(first.embedding);
  v.primitive_of = std::move(first.primitive_of);
  v.primitive_count = first.primitive_count;
  v.embedding2 = read_matrix<double>(archive, root + "/embedding2");
  v.behavior_of = to_int(archive.read_array<std::int32_t>(root + "/behavior_of").values);
  v.behavior_count = static_cast<int>(archive.read_attribute<std::int64_t>(root, "behavior_count"));
  v.transition_counts = read_matrix<std::int32_t>(archive, root + "/transition_counts").cast<int>();
  v.transitions = read_matrix<double>(archive, root + "/transitions");
  v.valid = read_matrix<std::uint8_t>(archive, root + "/valid");

  const ArrayData<double> weights = archive.read_array<double>(root + "/sample_weights");
  const ArrayData<double> coordinates = archive.read_array<double>(root + "/sample_coordinates");
  const ArrayData<double> durations = archive.read_array<double>(root + "/sample_durations");
  const std::size_t n = v.primitive_of.size();
  const Eigen::Index dims = v.embedding1.cols();
  if (weights.shape.size() != 2 || weights.shape[0] != n || coordinates.shape.size() != 3 ||
      static_cast<int>(coordinates.shape[0]) != v.primitive_count || coordinates.shape[1] != weights.shape[1] ||
      static_cast<Eigen::Index>(coordinates.shape[2]) != dims ||
      durations.values.size() != coordinates.shape[0] * coordinates.shape[1]) {
    throw ArchiveError(archive.path() + ": " + root +
                       ": sample_weights [segment, sample], sample_coordinates [primitive, sample, " +
                       "dimension] and sample_durations [primitive, sample] disagree with " + std::to_string(n) +
                       " segments and " + std::to_string(v.primitive_count) + " primitives");
  }
  const Eigen::Index count = static_cast<Eigen::Index>(weights.shape[1]);
  const ExemplarVectors vectors =
      read_exemplar_vectors(archive, session, out.origin, out.dof_names, out.normalized_frames);
  v.primitives.resize(v.primitive_count);
  for (std::size_t i = 0; i < n; ++i) v.primitives.at(v.primitive_of[i]).exemplars.push_back(static_cast<int>(i));
  for (int p = 0; p < v.primitive_count; ++p) {
    PrimitiveModule& m = v.primitives[p];
    const Eigen::Index size = static_cast<Eigen::Index>(m.exemplars.size());
    m.sample_coordinates = Eigen::Map<const RowMajorD>(coordinates.values.data() + p * count * dims, count, dims);
    m.sample_durations_s = Eigen::Map<const Eigen::VectorXd>(durations.values.data() + p * count, count);
    m.exemplar_coordinates.resize(size, dims);
    m.exemplar_vectors.resize(size, vectors.values.cols());
    m.exemplar_durations_s.resize(size);
    m.sample_weights.resize(count, size);
    for (Eigen::Index e = 0; e < size; ++e) {
      const int segment = m.exemplars[e];
      m.exemplar_coordinates.row(e) = v.embedding1.row(segment);
      m.exemplar_vectors.row(e) = vectors.values.row(segment);
      m.exemplar_durations_s[e] = vectors.durations_s[segment];
      for (Eigen::Index s = 0; s < count; ++s) m.sample_weights(s, e) = weights.values[segment * count + s];
    }
  }
  v.behaviors.resize(v.behavior_count);
  for (int b = 0; b < v.behavior_count; ++b) {
    v.behaviors[b].components =
        to_int(archive.read_array<std::int32_t>(root + "/behaviors/" + std::to_string(b) + "/components").values);
  }
  for (std::size_t i = 0; i < v.behavior_of.size(); ++i)
    v.behaviors.at(v.behavior_of[i]).segments.push_back(static_cast<int>(i));
  return out;
}

Eigen::MatrixXf sample_frames(const StoredVocabulary& stored, int primitive, int sample) {
  const std::vector<PrimitiveModule>& primitives = stored.vocabulary.primitives;
  if (primitive < 0 || primitive >= static_cast<int>(primitives.size())) {
    throw std::out_of_range("sample_frames: primitive " + std::to_string(primitive) + " of " +
                            std::to_string(primitives.size()));
  }
  const Eigen::VectorXf trajectory = sample_trajectory(primitives[primitive], sample);
  const Eigen::Index frames = stored.normalized_frames;
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      trajectory.data(), frames, trajectory.size() / frames);
}

}  // namespace mv::io
