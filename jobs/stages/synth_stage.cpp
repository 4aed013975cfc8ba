#include "jobs/stages/synth_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/synth/body_curves.hpp"
#include "engine/synth/motion_quality.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/motion/atomic_file.hpp"
#include "io/motion/bvh.hpp"
#include "io/motion/parse_error.hpp"
#include "jobs/stages/stage_stamp.hpp"

namespace mv::jobs {

namespace fs = std::filesystem;

nlohmann::json synthesis_record(const std::string& session, const Synthesis& s, const SynthesisOptions& options) {
  nlohmann::json j;
  j["session"] = session;
  j["behavior"] = s.behaviors.empty() ? -1 : s.behaviors.front();
  j["behaviors"] = s.behaviors;
  j["frames"] = s.frames.rows();
  j["requested_frames"] =
      options.frames_each > 0 ? options.frames_each * static_cast<int>(s.behaviors.size()) : options.frames;
  j["fps"] = options.fps;
  j["seed"] = options.seed;
  j["blend_frames"] = options.blend_frames;
  j["strict"] = options.strict;
  j["hop_threshold_deg"] = options.hop.threshold_deg;
  j["stop"] = to_string(s.stop);
  nlohmann::json pieces = nlohmann::json::array();
  for (const SynthesisPiece& p : s.pieces) {
    pieces.push_back({{"behavior", p.behavior},
                      {"primitive", p.primitive},
                      {"sample", p.sample},
                      {"exemplar_segment", p.exemplar},
                      {"start_frame", p.start_frame},
                      {"end_frame", p.end_frame},
                      {"reason", to_string(p.reason)},
                      {"entry_frame", p.entry_frame},
                      {"seam_hop_deg", p.seam_hop_deg},
                      {"transition_probability", p.transition_probability}});
  }
  j["pieces"] = pieces;
  return j;
}

SynthesisBody synthesis_body(const std::vector<Motion>& streams, const io::SegmentOrigin& origin,
                             int normalized_frames) {
  SynthesisBody body;
  body.layout = body_layout(streams.front().skeleton);
  body.segments.resize(static_cast<Eigen::Index>(origin.stream_of.size()),
                       static_cast<Eigen::Index>(normalized_frames) * body.layout.values());
  const std::vector<std::string> channels = streams.front().skeleton.channel_names();
  for (std::size_t i = 0; i < streams.size(); ++i) {
    if (streams[i].skeleton.channel_names() != channels) {
      throw std::invalid_argument("stream " + std::to_string(i) +
                                  " has other channels than stream 0; synthesis plays one skeleton");
    }
    std::vector<Segment> segments;
    std::vector<Eigen::Index> rows;
    for (std::size_t s = 0; s < origin.stream_of.size(); ++s) {
      if (origin.stream_of[s] != static_cast<int>(i)) continue;
      segments.push_back({static_cast<int>(origin.start[s]), static_cast<int>(origin.end[s]), 0});
      rows.push_back(static_cast<Eigen::Index>(s));
    }
    const Eigen::MatrixXf curves =
        segment_body_curves(body_curves(streams[i], body.layout), body.layout, segments, normalized_frames);
    for (std::size_t r = 0; r < rows.size(); ++r) body.segments.row(rows[r]) = curves.row(static_cast<Eigen::Index>(r));
  }
  return body;
}

namespace {

/// What every synthesis of a session reads from the archive: its vocabulary, the source
/// skeleton (its root written heading first), every segment's whole-body curves, and the
/// capture's own seam and foot measures at the output rate. Read once per session: reading
/// it per behavior made `every_behavior` on a paper-scale stream take 46 s, almost all of it
/// re-reading the exemplars.
struct SynthesisSource {
  io::StoredVocabulary stored;
  Skeleton skeleton;
  SynthesisBody body;
  /// 99th percentile of how far the capture's joints turn per output frame (RMS over
  /// joints, FrameSteps::turn_rms_deg), degrees.
  double turn_p99_deg = 0.0;
  /// The most any one joint of the capture turns in one output frame's time, degrees.
  double turn_max_deg = 0.0;
  FootSliding sliding;
};

// The capture's steps over the frames that make one output frame's time, in degrees per
// output frame, appended to `steps`.
void capture_steps(const Motion& motion, double fps, std::vector<double>& steps, double& turn_max_deg) {
  const int stride = std::max(1, static_cast<int>(std::lround(motion.fps() / fps)));
  const FrameSteps s = frame_steps(motion, stride);
  const double per_output_frame = (1.0 / fps) / (stride * motion.frame_time_s);
  for (Eigen::Index i = 0; i < s.turn_rms_deg.size(); ++i) steps.push_back(s.turn_rms_deg[i] * per_output_frame);
  if (s.max_turn_deg.size() > 0) turn_max_deg = std::max(turn_max_deg, s.max_turn_deg.maxCoeff());
}

SynthesisSource read_synthesis_source(const io::ArchiveReader& archive, const std::string& session, double fps) {
  SynthesisSource source;
  source.stored = io::read_vocabulary(archive, session);
  const io::SessionInfo info = archive.session(session);
  std::vector<Motion> motions;
  for (const io::StreamInfo& stream : info.streams) motions.push_back(archive.read_motion(session, stream.name));
  source.skeleton = with_heading_first(motions.front().skeleton);
  try {
    source.body = synthesis_body(motions, source.stored.origin, source.stored.normalized_frames);
  } catch (const std::invalid_argument& e) {
    throw io::ArchiveError(archive.path() + ": session " + session + ": " + e.what());
  }
  std::vector<double> steps;
  double sliding_distance = 0.0;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const std::string& stream = info.streams[i].name;
    const int first = io::has_stream_segmentation(archive, session, stream)
                          ? io::read_stream_segmentation(archive, session, stream).stream.first_motion_frame
                          : 0;
    // The capture's own measures, without a converter's reference pose.
    const Motion capture{motions[i].skeleton, motions[i].frames.bottomRows(motions[i].frame_count() - first),
                         motions[i].frame_time_s};
    capture_steps(capture, fps, steps, source.turn_max_deg);
    const FootSliding sliding = foot_sliding(capture);
    sliding_distance += sliding.heights_per_s * sliding.contacts;
    source.sliding.contacts += sliding.contacts;
    source.sliding.speed += sliding.speed * sliding.contacts;
  }
  if (source.sliding.contacts > 0) {
    source.sliding.speed /= source.sliding.contacts;
    source.sliding.heights_per_s = sliding_distance / source.sliding.contacts;
  }
  if (!steps.empty()) {
    const std::size_t at =
        std::min(steps.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(steps.size())));
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(at), steps.end());
    source.turn_p99_deg = steps[at];
  }
  return source;
}

// Seams (each piece's first frame against the frame before) and foot sliding of `motion`,
// beside the capture's own.
nlohmann::json quality_record(const SynthesisSource& source, const Synthesis& synthesis, const Motion& motion) {
  const FrameSteps steps = frame_steps(motion);
  nlohmann::json seams = nlohmann::json::array();
  double worst = 0.0;
  for (std::size_t p = 1; p < synthesis.pieces.size(); ++p) {
    const Eigen::Index step = synthesis.pieces[p].start_frame - 1;
    if (step < 0 || step >= steps.turn_rms_deg.size()) continue;
    worst = std::max(worst, steps.turn_rms_deg[step]);
    seams.push_back({{"frame", step + 1},
                     {"turn_rms_deg", steps.turn_rms_deg[step]},
                     {"max_turn_deg", steps.max_turn_deg[step]},
                     {"channel_rms_deg", steps.channel_rms_deg[step]}});
  }
  const auto largest = [](const Eigen::VectorXd& v) { return v.size() > 0 ? v.maxCoeff() : 0.0; };
  const FootSliding sliding = foot_sliding(motion);
  nlohmann::json j;
  j["seams"] = {{"capture_turn_rms_p99_deg", source.turn_p99_deg}, {"max_turn_rms_deg", worst}, {"at", seams}};
  j["steps"] = {{"max_turn_rms_deg", largest(steps.turn_rms_deg)},
                {"max_turn_deg", largest(steps.max_turn_deg)},
                {"capture_max_turn_deg", source.turn_max_deg},
                {"max_channel_rms_deg", largest(steps.channel_rms_deg)}};
  j["foot_sliding"] = {{"output_heights_per_s", sliding.heights_per_s},
                       {"capture_heights_per_s", source.sliding.heights_per_s},
                       {"output_units_per_s", sliding.speed},
                       {"capture_units_per_s", source.sliding.speed}};
  return j;
}

// True when `record` is a synthesis record (what synth writes beside its BVH).
bool is_synthesis_record(const fs::path& record) {
  std::ifstream in(record);
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("pieces") && j.contains("hop_threshold_deg");
}

// Refuses to replace `bvh` or `record` when either exists and is not synth's own.
void refuse_foreign_files(const fs::path& bvh, const fs::path& record) {
  const bool ours = is_synthesis_record(record);
  for (const fs::path& path : {bvh, record}) {
    if (!path.empty() && fs::exists(path) && !ours) {
      throw io::ParseError(path.string(), 0,
                           "exists and was not written by synth; not overwritten (--force replaces it)");
    }
  }
}

SynthesizedFile write_synthesis(const SynthesisSource& source, const std::string& session,
                                const SynthesisOptions& options, const SynthesisTarget& target) {
  SynthesizedFile out;
  out.synthesis = synthesize(source.stored.vocabulary, source.stored.normalized_frames, options, &source.body);
  Motion motion;
  motion.skeleton = source.skeleton;
  motion.frame_time_s = 1.0 / options.fps;
  motion.frames = play_body_curves(source.skeleton, source.body.layout, out.synthesis.body_frames, options.fps);
  if (options.plant_feet) plant_feet(motion);
  const int requested =
      options.frames_each > 0 ? options.frames_each * static_cast<int>(out.synthesis.behaviors.size()) : options.frames;
  if (out.synthesis.stop == SynthesisStop::no_candidates) {
    spdlog::warn(
        "{}: behavior {}: stopped at {} of {} frames: nothing in the vocabulary starts within the hop threshold "
        "({} degrees) of where the motion ended",
        session, out.synthesis.pieces.back().behavior, motion.frame_count(), requested, options.hop.threshold_deg);
  }
  const bool to_stdout = target.bvh == "-";
  out.bvh_path = target.bvh;
  out.json_path = !target.record.empty() ? target.record
                  : to_stdout            ? std::string()
                                         : fs::path(target.bvh).replace_extension(".json").string();
  if (!target.force) refuse_foreign_files(to_stdout ? fs::path() : fs::path(out.bvh_path), out.json_path);
  io::BvhWriteOptions write;
  write.wrap_angles = true;
  if (to_stdout) {
    const std::string text = io::format_bvh(motion, write);
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  } else {
    if (!fs::path(out.bvh_path).parent_path().empty()) fs::create_directories(fs::path(out.bvh_path).parent_path());
    io::write_bvh(motion, out.bvh_path, write);
  }
  if (!out.json_path.empty()) {
    nlohmann::json record = synthesis_record(session, out.synthesis, options);
    record.update(quality_record(source, out.synthesis, motion));
    io::write_file_atomically(out.json_path, record.dump(2) + "\n");
  }
  return out;
}

}  // namespace

SynthesizedFile synthesize_to_file(const io::ArchiveReader& archive, const std::string& session,
                                   const SynthesisOptions& options, const SynthesisTarget& target) {
  return write_synthesis(read_synthesis_source(archive, session, options.fps), session, options, target);
}

std::vector<SynthesizedFile> synthesize_every_behavior(const io::ArchiveReader& archive, const std::string& session,
                                                       const SynthesisOptions& options, const std::string& directory,
                                                       bool force) {
  const SynthesisSource source = read_synthesis_source(archive, session, options.fps);
  std::vector<SynthesizedFile> files;
  for (int b = 0; b < source.stored.vocabulary.behavior_count; ++b) {
    SynthesisOptions o = options;
    o.behaviors = {b};
    const std::string path = (fs::path(directory) / session / ("behavior_" + std::to_string(b) + ".bvh")).string();
    files.push_back(write_synthesis(source, session, o, {path, "", force}));
    spdlog::info("{}: behavior {} -> {} ({} frames, {} pieces, {})", session, b, path,
                 files.back().synthesis.frames.rows(), files.back().synthesis.pieces.size(),
                 to_string(files.back().synthesis.stop));
  }
  return files;
}

io::StageStamp synth_stamp(const io::ArchiveReader& archive, const std::string& session, const io::Config& config) {
  const io::StageStamp vocabulary = io::read_vocabulary_stamp(archive, session);
  return make_stamp(io::stage_parameters_yaml(config, "synth"), {vocabulary.params_hash + ":" + vocabulary.input_hash});
}

namespace {

fs::path manifest_path(const std::string& directory, const std::string& session) {
  return fs::path(directory) / session / "synth.json";
}

}  // namespace

bool synthesis_is_current(const std::string& directory, const std::string& session, const io::StageStamp& stamp) {
  std::ifstream in(manifest_path(directory, session));
  if (!in) return false;
  const nlohmann::json manifest = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return manifest.is_object() && manifest.value("params_hash", "") == stamp.params_hash &&
         manifest.value("input_hash", "") == stamp.input_hash;
}

std::vector<SynthesizedFile> synthesize_session(const io::ArchiveReader& archive, const std::string& session,
                                                const io::Config& config, const std::string& directory,
                                                const io::StageStamp& stamp) {
  // Replace the session's earlier files: a rerun with fewer behaviors leaves none behind.
  const fs::path session_dir = fs::path(directory) / session;
  fs::remove_all(session_dir);
  std::vector<SynthesizedFile> files;
  if (config.synth.every_behavior) {
    files = synthesize_every_behavior(archive, session, config.synth.options, directory, /*force=*/true);
  } else {
    files.push_back(synthesize_to_file(archive, session, config.synth.options,
                                       {(session_dir / "synthesized.bvh").string(), "", true}));
  }
  nlohmann::json manifest;
  manifest["session"] = session;
  manifest["params_hash"] = stamp.params_hash;
  manifest["input_hash"] = stamp.input_hash;
  manifest["files"] = nlohmann::json::array();
  for (const SynthesizedFile& f : files) {
    manifest["files"].push_back({{"bvh", fs::path(f.bvh_path).filename().string()},
                                 {"record", fs::path(f.json_path).filename().string()},
                                 {"behaviors", f.synthesis.behaviors},
                                 {"frames", f.synthesis.frames.rows()}});
  }
  fs::create_directories(session_dir);
  io::write_file_atomically(manifest_path(directory, session).string(), manifest.dump(2) + "\n");
  return files;
}

}  // namespace mv::jobs
