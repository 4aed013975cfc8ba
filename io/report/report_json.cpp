#include "io/report/report_json.hpp"

namespace mv::io::report {

namespace {

using nlohmann::json;

template <class Matrix>
json matrix_json(const Matrix& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if constexpr (std::is_same_v<typename Matrix::Scalar, std::uint8_t>) {
        row.push_back(static_cast<int>(m(i, j)));
      } else {
        row.push_back(m(i, j));
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

json times_json(const std::vector<std::pair<std::string, double>>& times) {
  json out = json::object();
  for (const auto& [stage, s] : times) out[stage] = s;
  return out;
}

json paths_json(const std::vector<HandPaths>& paths) {
  json out = json::array();
  for (const HandPaths& h : paths) out.push_back({{"left", h.left}, {"right", h.right}});
  return out;
}

}  // namespace

json report_json(const Report& report) {
  json out;
  out["format"] = "motionvocab-report";
  out["format_version"] = 1;
  out["tool_version"] = report.tool_version;
  out["archive"] = report.archive_path;
  const RunProvenance& run = report.run;
  out["run"] = run.recorded ? json{{"run_id", run.run_id},           {"config", run.config},
                                   {"config_hash", run.config_hash}, {"tool_version", run.tool_version},
                                   {"threads", run.threads},         {"started", run.started},
                                   {"finished", run.finished},       {"stage_seconds", times_json(run.stage_seconds)}}
                            : json(nullptr);
  out["player_available"] = report.player_available;
  if (!report.player_available) out["player_missing_reason"] = report.player_missing_reason;
  json sessions = json::array();
  for (const SessionReport& s : report.sessions) {
    json j;
    j["name"] = s.name;
    j["page"] = s.page;
    j["profile"] = s.profile;
    j["frames"] = s.frames;
    j["duration_s"] = s.duration_s;
    json streams = json::array();
    for (const StreamEntry& t : s.streams) {
      streams.push_back({{"name", t.name}, {"source_path", t.source_path}, {"frames", t.frames}, {"fps", t.fps}});
    }
    j["streams"] = streams;
    j["has_segments"] = s.has_segments;
    j["has_vocabulary"] = s.has_vocabulary;
    json segments = json::array();
    for (const SegmentEntry& g : s.segments) {
      segments.push_back({{"stream", g.stream},
                          {"start", g.start},
                          {"end", g.end},
                          {"primitive", g.primitive},
                          {"behavior", g.behavior}});
    }
    j["segments"] = segments;
    j["embedding1"] = matrix_json(s.embedding1);
    j["embedding2"] = matrix_json(s.embedding2);
    j["primitive_count"] = s.primitive_count;
    j["behavior_count"] = s.behavior_count;
    j["behavior_grouping"] = s.behavior_grouping;
    json sensitivity = json::array();
    for (const SensitivityRow& r : s.sensitivity) {
      sensitivity.push_back({{"parameter", r.parameter},
                             {"derived_with", r.base_value},
                             {"value", r.value},
                             {"primitives", r.primitives},
                             {"primitive_singletons", r.primitive_singletons},
                             {"behaviors", r.behaviors},
                             {"behavior_singletons", r.behavior_singletons},
                             {"primitive_stability_ari", r.primitive_stability},
                             {"behavior_stability_ari", r.behavior_stability}});
    }
    j["sensitivity"] = sensitivity;
    json primitives = json::array();
    for (const PrimitiveEntry& p : s.primitives) {
      primitives.push_back(
          {{"exemplars", p.exemplars},
           {"box_min", p.box_min},
           {"box_max", p.box_max},
           {"sample_count", p.sample_count},
           {"distinct_samples", p.distinct_samples},
           {"mean_exemplar_duration_s", p.mean_exemplar_duration_s},
           {"hand_paths", {{"exemplars", paths_json(p.exemplar_paths)}, {"samples", paths_json(p.sample_paths)}}}});
    }
    j["primitives"] = primitives;
    json behaviors = json::array();
    for (const BehaviorEntry& b : s.behaviors)
      behaviors.push_back({{"components", b.components}, {"segment_count", b.segment_count}});
    j["behaviors"] = behaviors;
    j["transition_counts"] = matrix_json(s.transition_counts);
    j["transitions"] = matrix_json(s.transitions);
    j["valid"] = matrix_json(s.valid);
    if (s.selection) {
      const auto pass = [](const PassEvidence& e) {
        json scores = json::object();
        for (const auto& [name, values] : e.scores) scores[name] = values;
        return json{{"k_tried", e.k},
                    {"geodesic_correlation_with_next_k", e.geodesic_correlation},
                    {"chosen_k", e.chosen_k},
                    {"residual_variance", e.residual_variance},
                    {"chosen_dims", e.chosen_dims},
                    {"separations", e.separations},
                    {"clusters", e.clusters},
                    {"scores", scores},
                    {"chosen_separation", e.chosen_separation}};
      };
      j["selection"] = {{"primitives", pass(s.selection->primitives)}, {"behaviors", pass(s.selection->behaviors)}};
    }
    j["hands"] = {{"left", s.left_hand}, {"right", s.right_hand}};
    json player = json::array();
    for (const PlayerSource& p : s.player) {
      player.push_back({{"kind", p.kind},
                        {"label", p.label},
                        {"key", p.key},
                        {"script", p.script},
                        {"start_frame", p.start_frame},
                        {"end_frame", p.end_frame},
                        {"bvh", p.bvh_file}});
    }
    j["player"] = player;
    j["stage_seconds"] = times_json(s.stage_seconds);
    j["caps"] = s.caps;
    sessions.push_back(std::move(j));
  }
  out["sessions"] = sessions;
  return out;
}

}  // namespace mv::io::report
