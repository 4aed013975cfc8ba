#include "jobs/stages/synth_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "engine/synth/synthesized_motion.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/motion/atomic_file.hpp"
#include "io/motion/bvh.hpp"
#include "jobs/stages/stage_stamp.hpp"

namespace mv::jobs {

namespace fs = std::filesystem;

nlohmann::json synthesis_record(const std::string& session, const Synthesis& s, const SynthesisOptions& options) {
  nlohmann::json j;
  j["session"] = session;
  j["behavior"] = s.behavior;
  j["frames"] = s.frames.rows();
  j["requested_frames"] = options.frames;
  j["fps"] = options.fps;
  j["seed"] = options.seed;
  j["blend_frames"] = options.blend_frames;
  j["hop_threshold_deg"] = options.hop.threshold_deg;
  j["stop"] = to_string(s.stop);
  nlohmann::json pieces = nlohmann::json::array();
  for (const SynthesisPiece& p : s.pieces) {
    pieces.push_back({{"primitive", p.primitive},
                      {"sample", p.sample},
                      {"start_frame", p.start_frame},
                      {"end_frame", p.end_frame},
                      {"seam_hop_deg", p.seam_hop_deg},
                      {"transition_probability", p.transition_probability}});
  }
  j["pieces"] = pieces;
  return j;
}

namespace {

/// What every synthesis of a session reads from the archive: its vocabulary, the source
/// skeleton with the vocabulary's DOF columns, and the mean pose (reference poses left
/// out). Read once per session: reading it per behavior made `every_behavior` on a
/// paper-scale stream take 46 s, almost all of it re-reading the exemplars.
struct SynthesisSource {
  io::StoredVocabulary stored;
  Skeleton skeleton;
  std::vector<int> columns;
  Eigen::RowVectorXf mean;
};

SynthesisSource read_synthesis_source(const io::ArchiveReader& archive, const std::string& session) {
  SynthesisSource source;
  source.stored = io::read_vocabulary(archive, session);
  const io::SessionInfo info = archive.session(session);
  std::vector<Motion> streams;
  std::vector<int> first_frames;
  for (const io::StreamInfo& stream : info.streams) {
    streams.push_back(archive.read_motion(session, stream.name));
    first_frames.push_back(io::has_stream_segmentation(archive, session, stream.name)
                               ? io::read_stream_segmentation(archive, session, stream.name).stream.first_motion_frame
                               : 0);
  }
  std::vector<const Motion*> pointers;
  for (const Motion& m : streams) pointers.push_back(&m);
  source.skeleton = streams.front().skeleton;
  const std::vector<std::string> names = source.skeleton.channel_names();
  for (const std::string& dof : source.stored.dof_names) {
    const auto it = std::find(names.begin(), names.end(), dof);
    if (it == names.end()) throw io::ArchiveError(archive.path() + ": vocabulary DOF '" + dof + "' is not a channel of " + session);
    source.columns.push_back(static_cast<int>(it - names.begin()));
  }
  source.mean = mean_pose(pointers, first_frames);
  return source;
}

SynthesizedFile write_synthesis(const SynthesisSource& source, const std::string& session, const SynthesisOptions& options,
                                const std::string& bvh_path) {
  SynthesizedFile out;
  out.synthesis = synthesize(source.stored.vocabulary, source.stored.normalized_frames, options);
  const Motion motion = synthesized_motion(source.skeleton, source.columns, source.mean, out.synthesis.frames, options.fps);
  out.bvh_path = bvh_path;
  out.json_path = (fs::path(bvh_path).replace_extension(".json")).string();
  if (!fs::path(bvh_path).parent_path().empty()) fs::create_directories(fs::path(bvh_path).parent_path());
  io::write_bvh(motion, bvh_path);
  io::write_file_atomically(out.json_path, synthesis_record(session, out.synthesis, options).dump(2) + "\n");
  return out;
}

}  // namespace

SynthesizedFile synthesize_to_file(const io::ArchiveReader& archive, const std::string& session,
                                   const SynthesisOptions& options, const std::string& bvh_path) {
  return write_synthesis(read_synthesis_source(archive, session), session, options, bvh_path);
}

std::vector<SynthesizedFile> synthesize_every_behavior(const io::ArchiveReader& archive, const std::string& session,
                                                      const SynthesisOptions& options, const std::string& directory) {
  const SynthesisSource source = read_synthesis_source(archive, session);
  std::vector<SynthesizedFile> files;
  for (int b = 0; b < source.stored.vocabulary.behavior_count; ++b) {
    SynthesisOptions o = options;
    o.behavior = b;
    const std::string path = (fs::path(directory) / session / ("behavior_" + std::to_string(b) + ".bvh")).string();
    files.push_back(write_synthesis(source, session, o, path));
    spdlog::info("{}: behavior {} -> {} ({} frames, {} pieces, {})", session, b, path, files.back().synthesis.frames.rows(),
                 files.back().synthesis.pieces.size(), to_string(files.back().synthesis.stop));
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
    files = synthesize_every_behavior(archive, session, config.synth.options, directory);
  } else {
    files.push_back(synthesize_to_file(archive, session, config.synth.options, (session_dir / "synthesized.bvh").string()));
  }
  nlohmann::json manifest;
  manifest["session"] = session;
  manifest["params_hash"] = stamp.params_hash;
  manifest["input_hash"] = stamp.input_hash;
  manifest["files"] = nlohmann::json::array();
  for (const SynthesizedFile& f : files) {
    manifest["files"].push_back({{"bvh", fs::path(f.bvh_path).filename().string()},
                                 {"record", fs::path(f.json_path).filename().string()},
                                 {"behavior", f.synthesis.behavior},
                                 {"frames", f.synthesis.frames.rows()}});
  }
  fs::create_directories(session_dir);
  io::write_file_atomically(manifest_path(directory, session).string(), manifest.dump(2) + "\n");
  return files;
}

}  // namespace mv::jobs
