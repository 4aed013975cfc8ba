#include "jobs/stages/derive_stage.hpp"

#include <spdlog/spdlog.h>

#include "engine/eval/sequence_modularity.hpp"
#include "engine/segment/segment_statistics.hpp"
#include "io/archive/segmentation_store.hpp"
#include "jobs/signals/stop_request.hpp"
#include "jobs/stages/stage_stamp.hpp"

namespace mv::jobs {

DeriveInput derive_input(const io::ArchiveReader& archive, const std::string& session) {
  const io::SessionInfo info = archive.session(session);
  DeriveInput input;
  Eigen::Index rows = 0, cols = -1;
  std::vector<io::StoredSegmentation> streams;
  for (const io::StreamInfo& stream : info.streams) {
    if (!io::has_stream_segmentation(archive, session, stream.name)) {
      throw std::invalid_argument("stream '" + stream.name + "' has no segments (run segment first)");
    }
    streams.push_back(io::read_stream_segmentation(archive, session, stream.name));
    const io::StoredSegmentation& s = streams.back();
    if (cols >= 0 && (s.stream.normalized.cols() != cols || s.dof_names != input.dof_names)) {
      throw std::invalid_argument("streams were segmented with different DOFs");
    }
    cols = s.stream.normalized.cols();
    input.dof_names = s.dof_names;
    rows += s.stream.normalized.rows();
  }
  if (rows == 0) throw std::invalid_argument("no segments");
  input.segments.vectors.resize(rows, cols);
  input.segments.normalized_frames = static_cast<int>(cols / static_cast<Eigen::Index>(input.dof_names.size()));
  Eigen::Index at = 0;
  for (std::size_t t = 0; t < streams.size(); ++t) {
    const StreamSegmentation& s = streams[t].stream;
    input.segments.vectors.middleRows(at, s.normalized.rows()) = s.normalized;
    // Whole-body statistics from the stream's frames, for behaviors as regimes; streams
    // captured with other channels leave them out (only regimes need them, and say why).
    const Motion motion = archive.read_motion(session, info.streams[t].name);
    const std::vector<int> channels = body_channels(motion.skeleton);
    const std::vector<std::string> names = statistic_names(motion.skeleton, channels);
    if (t == 0) {
      input.statistic_names = names;
      input.segments.statistics.resize(rows, 2 * static_cast<Eigen::Index>(names.size()));
      input.segments.statistic_is_angle = statistics_angle_columns(motion.skeleton, channels);
    }
    if (names != input.statistic_names && input.segments.statistics_missing.empty()) {
      input.segments.statistics_missing =
          "stream '" + info.streams[t].name + "' has other channels than stream '" + info.streams[0].name + "'";
    }
    if (input.segments.statistics_missing.empty()) {
      input.segments.statistics.middleRows(at, s.normalized.rows()) = segment_statistics(motion, channels, s.segments);
    }
    at += s.normalized.rows();
    for (const Segment& seg : s.segments) {
      input.segments.stream_of.push_back(static_cast<int>(t));
      input.segments.durations_s.push_back(seg.length() * info.streams[t].frame_time_s);
      input.origin.stream_of.push_back(static_cast<int>(t));
      input.origin.start.push_back(seg.start);
      input.origin.end.push_back(seg.end);
    }
  }
  if (!input.segments.statistics_missing.empty()) {
    input.segments.statistics.resize(0, 0);
    input.segments.statistic_is_angle.clear();
  }
  return input;
}

io::StageStamp derive_stamp(const io::ArchiveReader& archive, const std::string& session, const io::Config& config) {
  std::vector<std::string> inputs;
  for (const io::StreamInfo& stream : archive.session(session).streams) {
    const io::StageStamp s = io::read_segmentation_stamp(archive, session, stream.name);
    inputs.push_back(s.params_hash + ":" + s.input_hash);
  }
  return make_stamp(io::stage_parameters_yaml(config, "derive"), inputs);
}

nlohmann::json vocabulary_summary(const std::string& session, const Vocabulary& v, const DeriveInput& input,
                                  const io::Config& config) {
  nlohmann::json j;
  j["session"] = session;
  j["segments"] = v.primitive_of.size();
  j["streams"] = input.segments.stream_of.empty() ? 0 : input.segments.stream_of.back() + 1;
  j["dofs"] = input.dof_names.size();
  j["primitives"] = v.primitive_count;
  j["primitive_singletons"] = v.primitive_clustering.singleton_count();
  j["primitive_sizes"] = v.primitive_clustering.cluster_sizes;
  j["behaviors"] = v.behavior_count;
  j["behavior_singletons"] = v.behavior_clustering.singleton_count();
  j["behavior_sizes"] = v.behavior_clustering.cluster_sizes;
  std::vector<std::vector<int>> components;
  for (const Behavior& b : v.behaviors) components.push_back(b.components);
  j["behavior_components"] = components;
  // How the behaviors were grouped, and how well they follow the order of performance.
  j["behavior_grouping"] = std::string(to_string(config.derive.behavior_grouping));
  if (!v.regime_counts.empty()) {
    j["regimes"] = {
        {"dims", v.embedding2.cols()}, {"behaviors_tried", v.regime_counts}, {"silhouettes", v.regime_silhouettes}};
  }
  if (!v.notes.empty()) j["notes"] = v.notes;
  j["behavior_sequence_modularity"] = sequence_modularity(v.behavior_of, input.segments.stream_of);
  j["transitions_observed"] = (v.transition_counts.array() > 0).count();
  j["transitions_valid"] = (v.valid.array() > 0).count();
  auto pass = [](const StIsomapSummary& s, const Clustering& c, int k, int dims, double separation) {
    nlohmann::json p;
    p["k"] = k;
    p["dims"] = dims;
    p["relative_separation"] = separation;
    p["status"] = std::string(to_string(s.status));
    p["message"] = s.message;
    p["ctn_pairs"] = s.ctn_pairs;
    p["ctn_components"] = s.ctn_components;
    p["graph_edges"] = s.graph_edges;
    p["graph_components"] = s.graph_components;
    p["joining_links"] = s.joining_links;
    p["separation_used"] = c.separation_used;
    p["embedding_scale"] = c.embedding_scale;
    p["seconds"] = s.times.total_s;
    return p;
  };
  j["primitive_pass"] =
      pass(v.primitive_summary, v.primitive_clustering, v.primitive_k, v.primitive_dims, v.primitive_separation);
  j["behavior_pass"] =
      pass(v.behavior_summary, v.behavior_clustering, v.behavior_k, v.behavior_dims, v.behavior_separation);
  if (v.selection) {
    // The evidence of the label-free choice (derive.auto), for the report and for people.
    auto evidence = [](const PassSelection& s) {
      return nlohmann::json{
          {"k_tried", s.k},
          {"graph_components", s.components},
          {"geodesic_correlation_with_next_k", s.geodesic_correlation},
          {"chosen_k", s.chosen_k},
          {"residual_variance",
           std::vector<double>(s.residual_variance.data(), s.residual_variance.data() + s.residual_variance.size())},
          {"behavior_score_by_dims", s.dims_score},
          {"chosen_dims", s.chosen_dims},
          {"separations", s.separations},
          {"clusters", s.clusters},
          {"sequence_modularity", s.modularity},
          {"stability", s.stability},
          {"behavior_score", s.score},
          {"successor_agreement", s.successor_agreement},
          {"plateau", {s.plateau_first, s.plateau_last}},
          {"chosen_separation", s.chosen_separation}};
    };
    j["selection"] = {{"primitives", evidence(v.selection->primitives)},
                      {"behaviors", evidence(v.selection->behaviors)}};
  }
  j["parameters"] = io::stage_parameters_yaml(config, "derive");
  return j;
}

VocabularyOptions options_chosen(const io::ArchiveReader& archive, const std::string& vocab_root,
                                 VocabularyOptions derived_with) {
  if (!derived_with.auto_select) return derived_with;
  const nlohmann::json summary = nlohmann::json::parse(archive.read_attribute<std::string>(vocab_root, "summary"));
  auto apply = [](const nlohmann::json& pass, StIsomapOptions& embedding, double& separation) {
    embedding.k = pass.at("k").get<int>();
    embedding.dims = pass.at("dims").get<int>();
    separation = pass.at("relative_separation").get<double>();
  };
  apply(summary.at("primitive_pass"), derived_with.primitive_embedding,
        derived_with.primitive_clustering.relative_separation);
  apply(summary.at("behavior_pass"), derived_with.behavior_embedding,
        derived_with.behavior_clustering.relative_separation);
  derived_with.auto_select = false;
  return derived_with;
}

StageSummary run_derive_stage(io::ArchiveWriter& archive, const io::Config& config,
                              const std::vector<std::string>& sessions, bool force) {
  StageSummary summary;
  for (const std::string& session : select_sessions(archive, sessions)) {
    throw_if_stop_requested();  // between sessions: earlier ones are committed
    try {
      const io::StageStamp stamp = derive_stamp(archive, session, config);
      const io::StageStamp stored = io::read_vocabulary_stamp(archive, session);
      if (!force && stored.params_hash == stamp.params_hash && stored.input_hash == stamp.input_hash) {
        ++summary.skipped;
        spdlog::info("{}: vocabulary up to date, skipped (--force recomputes)", session);
        continue;
      }
      const DeriveInput input = derive_input(archive, session);
      const Vocabulary v = derive_vocabulary(input.segments, config.derive);
      for (const std::string& note : v.notes) spdlog::warn("{}: {}", session, note);
      const nlohmann::json json = vocabulary_summary(session, v, input, config);
      io::write_vocabulary(archive, session, v, input.origin, input.dof_names, input.segments.normalized_frames, stamp,
                           json.dump());
      archive.commit();
      spdlog::info("{}: {} segments -> {} primitives ({} singletons), {} behaviors", session, v.primitive_of.size(),
                   v.primitive_count, v.primitive_clustering.singleton_count(), v.behavior_count);
      ++summary.done;
    } catch (const std::invalid_argument& e) {
      ++summary.failed;
      summary.failures.push_back(session + ": " + e.what());
      spdlog::error("{}: no vocabulary derived: {}", session, e.what());
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const io::ArchiveError*>(&e)) throw;
      ++summary.failed;
      summary.failures.push_back(session + ": " + e.what());
      spdlog::error("{}: no vocabulary derived: {}", session, e.what());
    }
  }
  return summary;
}

}  // namespace mv::jobs
