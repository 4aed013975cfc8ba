#include "jobs/stages/global_derive_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "io/archive/archive_layout.hpp"
#include "io/archive/geodesic_file.hpp"
#include "io/archive/segmentation_store.hpp"
#include "jobs/stages/global_primitive_pass.hpp"
#include "jobs/stages/stage_stamp.hpp"

namespace mv::jobs {

GlobalDeriveInput global_derive_input(const io::ArchiveReader& archive) {
  GlobalDeriveInput g;
  std::vector<DeriveInput> parts;
  for (const std::string& session : archive.session_names()) {
    try {
      DeriveInput part = derive_input(archive, session);
      if (!parts.empty() && part.dof_names != parts.front().dof_names) {
        throw std::invalid_argument("segmented with other DOFs (" + std::to_string(part.dof_names.size()) +
                                    ") than session '" + g.sessions.front() + "' (" +
                                    std::to_string(parts.front().dof_names.size()) + ")");
      }

      g.sessions.push_back(session);
      parts.push_back(std::move(part));
    } catch (const std::invalid_argument& e) {
      g.skipped.push_back(session + ": " + e.what());
    }
  }
  if (parts.empty()) throw std::invalid_argument("no session of the archive has segments (run segment first)");
  Eigen::Index rows = 0;
  for (const DeriveInput& p : parts) rows += p.segments.vectors.rows();
  DeriveInput& all = g.input;
  all.dof_names = parts.front().dof_names;
  all.segments.normalized_frames = parts.front().segments.normalized_frames;
  all.statistic_names = parts.front().statistic_names;
  all.segments.vectors.resize(rows, parts.front().segments.vectors.cols());
  // Statistics only when every session has them over the same quantities (regimes need them).
  for (std::size_t p = 0; p < parts.size() && all.segments.statistics_missing.empty(); ++p) {
    if (!parts[p].segments.statistics_missing.empty()) {
      all.segments.statistics_missing = "session '" + g.sessions[p] + "': " + parts[p].segments.statistics_missing;
    } else if (parts[p].statistic_names != all.statistic_names) {
      all.segments.statistics_missing =
          "session '" + g.sessions[p] + "' was captured with other channels than session '" + g.sessions.front() + "'";
    }
  }
  const bool statistics = all.segments.statistics_missing.empty();
  if (statistics) {
    all.segments.statistics.resize(rows, parts.front().segments.statistics.cols());
    all.segments.statistic_is_angle = parts.front().segments.statistic_is_angle;
  }
  Eigen::Index at = 0;
  int stream_base = 0;
  for (const DeriveInput& p : parts) {
    g.session_first.push_back(at);
    all.segments.vectors.middleRows(at, p.segments.vectors.rows()) = p.segments.vectors;
    if (statistics) all.segments.statistics.middleRows(at, p.segments.statistics.rows()) = p.segments.statistics;
    at += p.segments.vectors.rows();
    int streams = 0;
    for (size_t i = 0; i < p.segments.stream_of.size(); ++i) {
      all.segments.stream_of.push_back(stream_base + p.segments.stream_of[i]);
      all.segments.durations_s.push_back(p.segments.durations_s[i]);
      all.origin.stream_of.push_back(stream_base + p.origin.stream_of[i]);
      all.origin.start.push_back(p.origin.start[i]);
      all.origin.end.push_back(p.origin.end[i]);
      g.session_stream_of.push_back(p.segments.stream_of[i]);
      streams = std::max(streams, p.segments.stream_of[i] + 1);
    }
    stream_base += streams;
  }
  g.session_first.push_back(at);
  return g;
}

PrimitiveMap map_primitives(const std::vector<int>& session_primitive_of, const std::vector<int>& global_primitive_of,
                            int session_primitives) {
  if (session_primitive_of.size() != global_primitive_of.size()) {
    throw std::invalid_argument("map_primitives: " + std::to_string(session_primitive_of.size()) + " session labels, " +
                                std::to_string(global_primitive_of.size()) + " global labels");
  }
  const int global_count =
      global_primitive_of.empty() ? 0 : *std::max_element(global_primitive_of.begin(), global_primitive_of.end()) + 1;
  Eigen::MatrixXi counts = Eigen::MatrixXi::Zero(session_primitives, std::max(global_count, 1));
  for (size_t i = 0; i < session_primitive_of.size(); ++i) ++counts(session_primitive_of[i], global_primitive_of[i]);
  PrimitiveMap map;
  for (int p = 0; p < session_primitives; ++p) {
    Eigen::Index best = 0;
    const int largest = counts.row(p).maxCoeff(&best);  // first maximum on ties
    const int total = counts.row(p).sum();
    map.global_of.push_back(total > 0 ? static_cast<int>(best) : -1);
    map.share.push_back(total > 0 ? static_cast<double>(largest) / total : 0.0);
  }
  return map;
}

namespace {

io::StageStamp global_stamp(const io::ArchiveReader& archive, const GlobalDeriveInput& g, const io::Config& config) {
  std::vector<std::string> inputs;
  for (const std::string& session : g.sessions) {
    for (const io::StreamInfo& stream : archive.session(session).streams) {
      const io::StageStamp s = io::read_segmentation_stamp(archive, session, stream.name);
      inputs.push_back(session + "/" + stream.name + ":" + s.params_hash + ":" + s.input_hash);
    }
  }
  return make_stamp(io::stage_parameters_yaml(config, "global"), inputs);
}

// <scratch_dir or the archive's directory>/<archive file name><suffix>
std::string beside_archive(const io::ArchiveReader& archive, const io::GlobalConfig& global,
                           const std::string& suffix) {
  const std::filesystem::path archive_path(archive.path());
  const std::filesystem::path dir =
      global.scratch_dir.empty() ? archive_path.parent_path() : std::filesystem::path(global.scratch_dir);
  return (dir / (archive_path.filename().string() + suffix)).string();
}

std::string scratch_path(const io::ArchiveReader& archive, const io::GlobalConfig& global, const char* pass) {
  return beside_archive(archive, global, std::string(".geodesics-") + pass + ".h5");
}

// How a pass embedded: "pca", or the geodesic method of its (ST-)Isomap.
std::string pass_method(const StIsomapSummary& s) {
  return std::string(s.mode == EmbeddingMode::pca ? "pca" : to_string(s.geodesic_method));
}

void write_global_extras(io::ArchiveWriter& archive, const GlobalDeriveInput& g, const Vocabulary& v) {
  const std::string root = io::layout::vocab_path(kGlobalVocabulary);
  archive.write_strings(root + "/session_names", g.sessions, "session");
  std::vector<std::int32_t> session_of, stream_in_session;
  for (size_t s = 0; s < g.sessions.size(); ++s) {
    for (Eigen::Index i = g.session_first[s]; i < g.session_first[s + 1]; ++i)
      session_of.push_back(static_cast<std::int32_t>(s));
  }
  for (int t : g.session_stream_of) stream_in_session.push_back(t);
  const bool big = session_of.size() > 4096;
  archive.write_array<std::int32_t>(root + "/segment_session", {session_of.size()}, session_of, {"segment", "", big});
  archive.write_array<std::int32_t>(root + "/segment_session_stream", {stream_in_session.size()}, stream_in_session,
                                    {"segment", "stream order within its session", big});
  archive.write_attribute<std::string>(root, "primitive_method", pass_method(v.primitive_summary));
  archive.write_attribute<std::string>(root, "behavior_method", pass_method(v.behavior_summary));
  archive.write_attribute<std::int64_t>(root, "landmarks", v.primitive_summary.landmarks);
  // Each session's primitives onto the global ones (sessions with a current vocabulary).
  for (size_t s = 0; s < g.sessions.size(); ++s) {
    const std::string& session = g.sessions[s];
    const std::string labels = io::layout::vocab_path(session) + "/primitive_of";
    if (!archive.exists(labels)) continue;
    const io::ArrayData<std::int32_t> stored = archive.read_array<std::int32_t>(labels);
    const Eigen::Index count = g.session_first[s + 1] - g.session_first[s];
    if (static_cast<Eigen::Index>(stored.values.size()) != count) {
      spdlog::warn("{}: its vocabulary has {} segments, its segmentation {}: no primitive map (run derive)", session,
                   stored.values.size(), count);
      continue;
    }
    const std::vector<int> session_labels(stored.values.begin(), stored.values.end());
    const std::vector<int> global_labels(v.primitive_of.begin() + g.session_first[s],
                                         v.primitive_of.begin() + g.session_first[s + 1]);
    const int primitives =
        session_labels.empty() ? 0 : *std::max_element(session_labels.begin(), session_labels.end()) + 1;
    const PrimitiveMap map = map_primitives(session_labels, global_labels, primitives);
    const std::string group = root + "/session_map/" + session;
    archive.create_group(group);
    const std::vector<std::int32_t> global_of(map.global_of.begin(), map.global_of.end());
    archive.write_array<std::int32_t>(group + "/global_primitive", {global_of.size()}, global_of,
                                      {"session_primitive", "global primitive (most of its segments)", false});
    archive.write_array<double>(group + "/share", {map.share.size()}, map.share,
                                {"session_primitive", "fraction of its segments in that global primitive", false});
  }
}

}  // namespace

StageSummary run_global_derive_stage(io::ArchiveWriter& archive, const io::Config& config, bool force) {
  StageSummary summary;
  const std::string root = io::layout::vocab_path(kGlobalVocabulary);
  try {
    const GlobalDeriveInput g = global_derive_input(archive);
    for (const std::string& why : g.skipped) spdlog::warn("global vocabulary leaves out {}", why);
    const io::StageStamp stamp = global_stamp(archive, g, config);
    if (!force && archive.exists(root)) {
      const io::StageStamp stored = io::read_vocabulary_stamp(archive, kGlobalVocabulary);
      if (stored.params_hash == stamp.params_hash && stored.input_hash == stamp.input_hash) {
        ++summary.skipped;
        spdlog::info("global vocabulary up to date, skipped (--force recomputes)");
        return summary;
      }
    }
    VocabularyOptions options = config.derive;
    config.global.apply(options);
    int scratch_files = 0;
    const auto factory = [&](Eigen::Index n) -> std::unique_ptr<GeodesicStore> {
      const std::string path = scratch_path(archive, config.global, ++scratch_files == 1 ? "primitives" : "behaviors");
      spdlog::info("blockwise geodesics of {} segments into {} ({:.1f} GB)", n, path, 4e-9 * double(n) * double(n));
      return std::make_unique<io::Hdf5GeodesicStore>(path, n, std::max(256, config.global.block_rows));
    };
    options.primitive_embedding.geodesic_store = factory;
    options.behavior_embedding.geodesic_store = factory;
    options.regimes.embedding.geodesic_store = factory;  // used when the regimes embed by (ST-)Isomap
    std::unique_ptr<GlobalPrimitivePass> kept;
    if (config.global.incremental) {
      kept =
          std::make_unique<GlobalPrimitivePass>(archive, beside_archive(archive, config.global, ".global-geodesics.h5"),
                                                stamp.params_hash, config.global.exact_max_points);
      options.primitive_pass = [&](PointMatrix points, const std::vector<Eigen::Index>& starts,
                                   const StIsomapOptions& o) { return (*kept)(std::move(points), starts, o); };
    }
    const Vocabulary v = derive_vocabulary(g.input.segments, options);
    nlohmann::json json = vocabulary_summary(kGlobalVocabulary, v, g.input, config);
    json["sessions"] = g.sessions;
    json["sessions_left_out"] = g.skipped;
    json["primitive_pass"]["method"] = pass_method(v.primitive_summary);
    json["behavior_pass"]["method"] = pass_method(v.behavior_summary);
    json["primitive_pass"]["landmarks"] = v.primitive_summary.landmarks;
    json["primitive_pass"]["update"] = kept ? kept->update() : "full: global.incremental is off";
    json["behavior_pass"]["landmarks"] = v.behavior_summary.landmarks;
    json["parameters"] = io::stage_parameters_yaml(config, "global");
    io::write_vocabulary(archive, kGlobalVocabulary, v, g.input.origin, g.input.dof_names,
                         g.input.segments.normalized_frames, stamp, json.dump());
    write_global_extras(archive, g, v);
    archive.write_attribute<std::string>(root, "primitive_update", json["primitive_pass"]["update"].get<std::string>());
    archive.commit();
    // Only now: kept geodesics that name this vocabulary must not exist without it. A failure
    // here loses only the next derive's head start (it will recompute), not this result.
    if (kept) {
      try {
        kept->keep(stamp.input_hash);
      } catch (const io::ArchiveError& e) {
        spdlog::warn("global vocabulary derived, but its geodesics were not kept (the next derive recomputes): {}",
                     e.what());
      }
    }
    spdlog::info("global vocabulary: {} sessions, {} segments -> {} primitives, {} behaviors (methods {} / {})",
                 g.sessions.size(), v.primitive_of.size(), v.primitive_count, v.behavior_count,
                 pass_method(v.primitive_summary), pass_method(v.behavior_summary));
    ++summary.done;
    if (!g.skipped.empty()) {
      summary.failed += static_cast<int>(g.skipped.size());
      summary.failures.insert(summary.failures.end(), g.skipped.begin(), g.skipped.end());
    }
  } catch (const std::invalid_argument& e) {
    ++summary.failed;
    summary.failures.push_back(std::string(kGlobalVocabulary) + ": " + e.what());
    spdlog::error("no global vocabulary derived: {}", e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const io::ArchiveError*>(&e)) throw;
    ++summary.failed;
    summary.failures.push_back(std::string(kGlobalVocabulary) + ": " + e.what());
    spdlog::error("no global vocabulary derived: {}", e.what());
  }
  return summary;
}

}  // namespace mv::jobs
