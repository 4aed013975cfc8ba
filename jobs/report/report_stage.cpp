#include "jobs/report/report_stage.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/skeleton/forward_kinematics.hpp"
#include "engine/synth/body_curves.hpp"
#include "engine/synth/synthesis.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/run_store.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/config/profiles.hpp"
#include "io/motion/bvh.hpp"
#include "io/report/report_files.hpp"
#include "jobs/report/three_bundle.hpp"
#include "jobs/stages/parameter_sensitivity.hpp"
#include "jobs/stages/synth_stage.hpp"

namespace mv::jobs {

namespace fs = std::filesystem;
namespace rp = io::report;

namespace {

// The last run recorded in the archive, if any.
rp::RunProvenance provenance(const io::ArchiveReader& archive,
                             std::map<std::string, std::vector<std::pair<std::string, double>>>& per_session) {
  rp::RunProvenance out;
  const std::vector<io::RunRecord> runs = io::read_run_records(archive);
  if (runs.empty()) return out;
  const io::RunRecord& r = runs.back();
  out.recorded = true;
  out.run_id = r.run_id;
  out.config = r.config;
  out.config_hash = r.config_hash;
  out.tool_version = r.tool_version;
  out.threads = r.threads;
  out.started = r.started;
  out.finished = r.finished;
  // Whole-run time of a stage: the sum over sessions (sessions run concurrently, so this
  // is work, not elapsed time; the run's own wall time comes last).
  for (const io::RunSession& s : r.sessions) {
    auto& mine = per_session[s.session];
    for (const io::RunStage& stage : s.stages) {
      mine.emplace_back(stage.stage, stage.seconds);
      auto it = std::find_if(out.stage_seconds.begin(), out.stage_seconds.end(),
                             [&](const auto& e) { return e.first == stage.stage; });
      if (it == out.stage_seconds.end()) {
        out.stage_seconds.emplace_back(stage.stage, stage.seconds);
      } else {
        it->second += stage.seconds;
      }
    }
  }
  if (r.report_s > 0) out.stage_seconds.emplace_back("report", r.report_s);
  out.stage_seconds.emplace_back("run (wall)", r.wall_s);
  return out;
}

// The hand joints: the last joint of each arm substructure that is one of the profile's
// segment DOF joints (the hand, before fingers that do not drive the vector).
std::pair<int, int> hand_joints(const Skeleton& skeleton, const std::string& profile_name,
                                const std::vector<SkeletonProfile>& profiles) {
  const SkeletonProfile* chosen = nullptr;
  for (const SkeletonProfile& p : profiles) {
    if (p.name == profile_name) chosen = &p;
  }
  if (chosen == nullptr) {
    try {
      const std::string name = resolve_profile(skeleton, profiles).name;
      for (const SkeletonProfile& p : profiles) {
        if (p.name == name) chosen = &p;
      }
    } catch (const std::invalid_argument&) {
      return {-1, -1};
    }
  }
  if (chosen == nullptr) return {-1, -1};
  auto hand = [&](std::string_view side) {
    for (const NamedJointSet& set : chosen->substructures) {
      if (set.name.find(side) == std::string::npos || set.name.find("arm") == std::string::npos) continue;
      for (auto it = set.joints.rbegin(); it != set.joints.rend(); ++it) {
        if (std::find(chosen->dof_joints.begin(), chosen->dof_joints.end(), *it) != chosen->dof_joints.end()) {
          return skeleton.find_joint(*it);
        }
      }
      if (!set.joints.empty()) return skeleton.find_joint(set.joints.back());
    }
    return -1;
  };
  return {hand("left"), hand("right")};
}

// Hand paths of a motion in the root's frame, thinned to `points` evenly spaced frames.
rp::HandPaths hand_paths(const Motion& motion, int left, int right, int points) {
  const std::vector<int> joints = {left, right};
  const Eigen::MatrixXd p = joint_positions(motion, joints, {.in_root_frame = true, .use_end_sites = false});
  rp::HandPaths out;
  const Eigen::Index n = p.rows();
  const Eigen::Index keep = std::min<Eigen::Index>(n, std::max(points, 2));
  for (Eigen::Index k = 0; k < keep; ++k) {
    const Eigen::Index f = keep == 1 ? 0 : k * (n - 1) / (keep - 1);
    out.left.push_back({p(f, 0), p(f, 1), p(f, 2)});
    out.right.push_back({p(f, 3), p(f, 4), p(f, 5)});
  }
  return out;
}

// Indices 0..n-1 thinned to at most `cap`, evenly spread (all when n <= cap).
std::vector<int> spread(int n, int cap) {
  std::vector<int> out;
  if (n <= cap) {
    for (int i = 0; i < n; ++i) out.push_back(i);
  } else {
    for (int k = 0; k < cap; ++k) out.push_back(static_cast<int>(static_cast<long long>(k) * n / cap));
  }
  return out;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct SessionInputs {
  std::vector<Motion> motions;
  std::vector<int> first_frames;
  std::vector<io::StoredSegmentation> segmentations;  // one per stream when segmented
};

/// The label-free choice recorded in the vocabulary's summary (derive.auto), if any. Keys
/// an earlier version did not write come back empty.
std::optional<rp::SelectionEvidence> selection_evidence(const io::ArchiveReader& archive, const std::string& session) {
  const nlohmann::json summary =
      nlohmann::json::parse(archive.read_attribute<std::string>(io::layout::vocab_path(session), "summary"));
  if (!summary.contains("selection")) return std::nullopt;
  const auto numbers = [](const nlohmann::json& pass, const char* key) {
    std::vector<double> out;
    if (!pass.contains(key)) return out;
    for (const nlohmann::json& v : pass.at(key)) {
      out.push_back(v.is_number() ? v.get<double>()
                                  : std::numeric_limits<double>::quiet_NaN());  // NaN is stored as null
    }
    return out;
  };
  const auto pass = [&](const nlohmann::json& j, bool behaviors) {
    rp::PassEvidence e;
    e.k = j.value("k_tried", std::vector<int>{});
    e.geodesic_correlation = numbers(j, "geodesic_correlation_with_next_k");
    e.chosen_k = j.value("chosen_k", 0);
    e.residual_variance = numbers(j, "residual_variance");
    e.chosen_dims = j.value("chosen_dims", 0);
    e.separations = numbers(j, "separations");
    e.clusters = j.value("clusters", std::vector<int>{});
    if (behaviors) {
      e.scores = {{"score (maximised)", numbers(j, "behavior_score")},
                  {"sequence modularity", numbers(j, "sequence_modularity")},
                  {"stability", numbers(j, "stability")}};
    } else {
      e.scores = {{"successor agreement (maximised)", numbers(j, "successor_agreement")}};
    }
    e.chosen_separation = j.value("chosen_separation", 0.0);
    return e;
  };
  const nlohmann::json& selection = summary.at("selection");
  return rp::SelectionEvidence{pass(selection.at("primitives"), false), pass(selection.at("behaviors"), true)};
}

rp::SessionReport session_report(const io::ArchiveReader& archive, const io::SessionInfo& info, const std::string& page,
                                 const std::string& data_dir, const std::string& data_rel, const std::string& synth_dir,
                                 bool player, const std::vector<SkeletonProfile>& profiles,
                                 const ReportOptions& options) {
  rp::SessionReport s;
  s.name = info.name;
  s.page = page;
  SessionInputs in;
  for (const io::StreamInfo& stream : info.streams) {
    rp::StreamEntry e{stream.name, stream.source.source_path, static_cast<int>(stream.n_frames),
                      1.0 / stream.frame_time_s};
    s.frames += stream.n_frames;
    s.duration_s += static_cast<double>(stream.n_frames) * stream.frame_time_s;
    s.streams.push_back(e);
    in.motions.push_back(archive.read_motion(info.name, stream.name));
  }
  s.has_segments = !info.streams.empty();
  for (const io::StreamInfo& stream : info.streams)
    s.has_segments = s.has_segments && io::has_stream_segmentation(archive, info.name, stream.name);
  if (s.has_segments) {
    for (const io::StreamInfo& stream : info.streams) {
      in.segmentations.push_back(io::read_stream_segmentation(archive, info.name, stream.name));
      in.first_frames.push_back(in.segmentations.back().stream.first_motion_frame);
    }
    s.profile = in.segmentations.front().profile;
  } else {
    in.first_frames.assign(info.streams.size(), 0);
  }

  s.has_vocabulary = io::has_vocabulary(archive, info.name);
  io::StoredVocabulary stored;
  if (s.has_vocabulary) {
    stored = io::read_vocabulary(archive, info.name);
    const Vocabulary& v = stored.vocabulary;
    for (std::size_t i = 0; i < v.primitive_of.size(); ++i) {
      s.segments.push_back({stored.origin.stream_of[i], static_cast<int>(stored.origin.start[i]),
                            static_cast<int>(stored.origin.end[i]), v.primitive_of[i], v.behavior_of[i]});
    }
    s.embedding1 = v.embedding1;
    s.embedding2 = v.embedding2;
    s.primitive_count = v.primitive_count;
    s.behavior_count = v.behavior_count;
    s.transition_counts = v.transition_counts;
    s.transitions = v.transitions;
    s.valid = v.valid;
    s.selection = selection_evidence(archive, info.name);
    s.behavior_grouping = std::string(to_string(derived_with(stored, info.name).behavior_grouping));
    if (static_cast<int>(v.primitive_of.size()) <= options.max_sensitivity_segments) {
      for (const SensitivityScore& step :
           parameter_sensitivity(archive, stored, derive_input(archive, info.name), info.name)) {
        s.sensitivity.push_back({step.parameter, step.base_value, step.value, step.primitives,
                                 step.primitive_singletons, step.behaviors, step.behavior_singletons,
                                 step.primitive_stability, step.behavior_stability});
      }
    } else {
      s.caps.push_back(fmt::format("Sensitivity: left out, {} segments (more than {}, each step a derivation).",
                                   v.primitive_of.size(), options.max_sensitivity_segments));
    }
    for (const Behavior& b : v.behaviors) s.behaviors.push_back({b.components, static_cast<int>(b.segments.size())});
    for (const PrimitiveModule& m : v.primitives) {
      rp::PrimitiveEntry e;
      e.exemplars = m.exemplars;
      e.sample_count = m.sample_count();
      e.distinct_samples = distinct_sample_count(m);
      if (m.exemplar_coordinates.rows() > 0) {
        const Eigen::VectorXd lo = m.exemplar_coordinates.colwise().minCoeff(),
                              hi = m.exemplar_coordinates.colwise().maxCoeff();
        e.box_min.assign(lo.data(), lo.data() + lo.size());
        e.box_max.assign(hi.data(), hi.data() + hi.size());
      }
      double total = 0.0;
      for (const int i : m.exemplars)
        total += (s.segments[i].end - s.segments[i].start) / s.streams[s.segments[i].stream].fps;
      e.mean_exemplar_duration_s = m.exemplars.empty() ? 0.0 : total / static_cast<double>(m.exemplars.size());
      s.primitives.push_back(std::move(e));
    }
  } else if (s.has_segments) {
    for (std::size_t t = 0; t < in.segmentations.size(); ++t) {
      for (const Segment& g : in.segmentations[t].stream.segments)
        s.segments.push_back({static_cast<int>(t), g.start, g.end, -1, -1});
    }
  }
  if (in.motions.empty()) return s;

  // Hand paths (Fig. 3): exemplars from their stream's frames, samples played on the
  // session's skeleton with their whole body, as synthesis writes them.
  const Skeleton& skeleton = in.motions.front().skeleton;
  const auto [left, right] = hand_joints(skeleton, s.profile, profiles);
  SynthesisBody body;
  if (s.has_vocabulary) {
    try {
      body = jobs::synthesis_body(in.motions, stored.origin, stored.normalized_frames);
    } catch (const std::invalid_argument& e) {
      throw io::ArchiveError(archive.path() + ": session " + info.name + ": " + e.what());
    }
  }
  const Skeleton played = with_heading_first(skeleton);
  const int nf = stored.normalized_frames;
  auto sample_motion = [&](const PrimitiveModule& m, int k) {
    const double duration = m.sample_durations_s.size() > k ? m.sample_durations_s(k) : 1.0;
    const double fps = std::max(nf - 1, 1) / std::max(duration, 1e-6);
    return Motion{played, play_body_curves(played, body.layout, sample_body_curves(m, k, body), fps), 1.0 / fps};
  };
  if (left >= 0 && right >= 0) {
    s.left_hand = skeleton.joints[left].name;
    s.right_hand = skeleton.joints[right].name;
    for (int p = 0; p < s.primitive_count; ++p) {
      const PrimitiveModule& m = stored.vocabulary.primitives[p];
      rp::PrimitiveEntry& e = s.primitives[p];
      for (const int k : spread(static_cast<int>(m.exemplars.size()), options.max_path_exemplars)) {
        const rp::SegmentEntry& g = s.segments[m.exemplars[k]];
        const Motion& source = in.motions[g.stream];
        Motion piece{source.skeleton, source.frames.middleRows(g.start, std::max(1, g.end - g.start)),
                     source.frame_time_s};
        e.exemplar_paths.push_back(hand_paths(piece, left, right, options.path_points));
      }
      for (const int k : spread(e.distinct_samples < e.sample_count ? e.distinct_samples : e.sample_count,
                                options.max_path_samples)) {
        e.sample_paths.push_back(hand_paths(sample_motion(m, k), left, right, options.path_points));
      }
    }
    const int most_exemplars =
        s.primitives.empty()
            ? 0
            : static_cast<int>(
                  std::max_element(s.primitives.begin(), s.primitives.end(), [](const auto& a, const auto& b) {
                    return a.exemplars.size() < b.exemplars.size();
                  })->exemplars.size());
    if (most_exemplars > options.max_path_exemplars) {
      s.caps.push_back(
          fmt::format("Hand paths: at most {} exemplars per primitive are drawn (evenly chosen); report.json has the "
                      "same subset.",
                      options.max_path_exemplars));
    }
    if (!s.primitives.empty() && s.primitives.front().sample_count > options.max_path_samples) {
      s.caps.push_back(fmt::format("Hand paths: {} of {} interpolated samples per primitive are drawn.",
                                   options.max_path_samples, s.primitives.front().sample_count));
    }
  } else if (s.has_vocabulary) {
    s.caps.push_back(
        "No hand joints: the skeleton matches no profile with arm substructures, so hand paths are not drawn.");
  }

  if (!player) return s;
  // Player motions: each stream once (segments play their range of it), a few samples per
  // primitive, and the synthesised streams found on disk.
  std::vector<int> stream_frames;
  for (std::size_t t = 0; t < in.motions.size(); ++t) {
    Motion m = in.motions[t];
    const int frames = std::min(m.frame_count(), options.max_player_stream_frames);
    if (frames < m.frame_count()) {
      m.frames.conservativeResize(frames, Eigen::NoChange);
      s.caps.push_back(fmt::format("Player: stream {} is cut to its first {} of {} frames.", s.streams[t].name, frames,
                                   s.streams[t].frames));
    }
    stream_frames.push_back(frames);
    const std::string key = fmt::format("stream-{}", t);
    io::report::write_bvh_script((fs::path(data_dir) / (key + ".js")).string(), key,
                                 io::format_bvh(m, {.precision = 6}));
  }
  const std::vector<int> listed = spread(static_cast<int>(s.segments.size()), options.max_player_segments);
  if (listed.size() < s.segments.size()) {
    s.caps.push_back(
        fmt::format("Player: {} of {} source segments are listed (evenly chosen).", listed.size(), s.segments.size()));
  }
  for (const int i : listed) {
    const rp::SegmentEntry& g = s.segments[i];
    if (g.start >= stream_frames[g.stream]) continue;
    std::string label = fmt::format("segment {} · {} frames {}–{}", i, s.streams[g.stream].name, g.start, g.end);
    if (g.primitive >= 0) label += fmt::format(" · P{} · B{}", g.primitive, g.behavior);
    // End at the boundary frame itself: consecutive segments share their boundary posture.
    s.player.push_back({"segment", label, fmt::format("stream-{}", g.stream),
                        data_rel + "/" + fmt::format("stream-{}.js", g.stream), g.start,
                        std::min(g.end + 1, stream_frames[g.stream]), ""});
  }
  for (int p = 0; p < s.primitive_count; ++p) {
    const PrimitiveModule& m = stored.vocabulary.primitives[p];
    for (int k = 0; k < std::min<int>(options.player_samples, distinct_sample_count(m)); ++k) {
      const std::string key = fmt::format("sample-p{}-s{}", p, k);
      const std::string text = io::format_bvh(sample_motion(m, k), {.precision = 6});
      io::report::write_text_file((fs::path(data_dir) / (key + ".bvh")).string(), text);
      io::report::write_bvh_script((fs::path(data_dir) / (key + ".js")).string(), key, text);
      s.player.push_back({"sample", fmt::format("primitive {} · sample {}", p, k), key, data_rel + "/" + key + ".js", 0,
                          -1, data_rel + "/" + key + ".bvh"});
    }
  }
  if (s.primitive_count > 0) {
    s.caps.push_back(fmt::format("Player: {} interpolated samples per primitive are offered (of {}).",
                                 options.player_samples, s.primitives.front().sample_count));
  }
  const fs::path synth = fs::path(synth_dir) / info.name;
  if (!synth_dir.empty() && fs::is_directory(synth)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(synth)) {
      if (entry.is_regular_file() && entry.path().extension() == ".bvh") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      const std::string stem = rp::file_stem(file.stem().string());
      const std::string key = "synth-" + stem;
      const std::string text = read_text(file);
      io::report::write_text_file((fs::path(data_dir) / (key + ".bvh")).string(), text);
      io::report::write_bvh_script((fs::path(data_dir) / (key + ".js")).string(), key, text);
      std::string label = "synthesised · " + file.stem().string();
      fs::path record = file;
      record.replace_extension(".json");
      if (fs::exists(record)) {
        try {
          const nlohmann::json j = nlohmann::json::parse(read_text(record));
          label = fmt::format("synthesised · behavior {} · {} frames · {} pieces", j.at("behavior").get<int>(),
                              j.at("frames").get<int>(), j.at("pieces").size());
          if (j.contains("seams") && j.contains("foot_sliding")) {
            label +=
                fmt::format(" · seams ≤ {:.1f}° (capture p99 {:.1f}°) · feet slide {:.3f} (capture {:.3f}) heights/s",
                            j["seams"].at("max_turn_rms_deg").get<double>(),
                            j["seams"].at("capture_turn_rms_p99_deg").get<double>(),
                            j["foot_sliding"].at("output_heights_per_s").get<double>(),
                            j["foot_sliding"].at("capture_heights_per_s").get<double>());
          }
        } catch (const nlohmann::json::exception& e) {
          spdlog::warn("{}: unreadable synthesis record ({}); listed by file name", record.string(), e.what());
        }
      }
      s.player.push_back({"synth", label, key, data_rel + "/" + key + ".js", 0, -1, data_rel + "/" + key + ".bvh"});
    }
  }
  return s;
}

}  // namespace

ReportSummary write_report(const io::ArchiveReader& archive, const std::string& out_dir, const ReportOptions& options) {
  rp::Report report;
  report.archive_path = archive.path();
  report.tool_version = options.tool_version;
  std::map<std::string, std::vector<std::pair<std::string, double>>> per_session;
  report.run = provenance(archive, per_session);
  const ThreeBundle bundle = find_three_bundle(options.three_bundle);
  report.player_available = !bundle.path.empty();
  report.player_missing_reason = bundle.missing_reason;

  std::string synth_dir = options.synth_dir;
  if (synth_dir.empty()) {
    const fs::path beside = fs::absolute(archive.path()).parent_path() / "synth";
    if (fs::is_directory(beside)) synth_dir = beside.string();
  }
  const std::vector<SkeletonProfile> profiles = io::load_profiles(options.profiles);

  fs::create_directories(out_dir);
  ReportSummary summary;
  summary.directory = out_dir;
  std::vector<std::string> used;
  for (const io::SessionInfo& info : archive.sessions()) {
    // File names from session names, kept unique.
    std::string stem = rp::file_stem(info.name);
    while (std::find(used.begin(), used.end(), stem) != used.end()) stem += "_";
    used.push_back(stem);
    const std::string data_rel = "data/" + stem;
    const fs::path data_dir = fs::path(out_dir) / data_rel;
    if (fs::exists(data_dir)) fs::remove_all(data_dir);  // no stale motions from an earlier report
    rp::SessionReport s = session_report(archive, info, "session-" + stem + ".html", data_dir.string(), data_rel,
                                         synth_dir, report.player_available, profiles, options);
    if (auto it = per_session.find(info.name); it != per_session.end()) s.stage_seconds = it->second;
    spdlog::info("report: {}: {} segments, {} primitives, {} behaviors, {} player motions", s.name, s.segments.size(),
                 s.primitive_count, s.behavior_count, s.player.size());
    report.sessions.push_back(std::move(s));
  }
  rp::write_report_files(report, out_dir, bundle.path);
  summary.index_html = (fs::path(out_dir) / "index.html").string();
  summary.report_json = (fs::path(out_dir) / "report.json").string();
  summary.sessions = static_cast<int>(report.sessions.size());
  summary.player = report.player_available;
  if (!report.player_available) summary.notes.push_back("3D player not available: " + report.player_missing_reason);
  for (const rp::SessionReport& s : report.sessions) {
    for (const std::string& cap : s.caps) summary.notes.push_back(s.name + ": " + cap);
  }
  return summary;
}

}  // namespace mv::jobs
