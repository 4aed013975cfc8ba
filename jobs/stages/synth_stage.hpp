#pragma once
// The synth stage: motion synthesised from a session's behaviors, written as BVH on the
// session's source skeleton with a JSON record of every piece beside it.

#include <nlohmann/json.hpp>
#include <string>

#include "engine/synth/synthesis.hpp"
#include "io/archive/archive.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/config/config.hpp"

namespace mv::jobs {

struct SynthesizedFile {
  std::string bvh_path;
  std::string json_path;
  Synthesis synthesis;
};

/// Whole-body curves (engine/synth/body_curves.hpp) of every segment of `origin`, from the
/// session's streams in stream order. Throws std::invalid_argument when the streams differ
/// in channels (synthesis plays one skeleton).
SynthesisBody synthesis_body(const std::vector<Motion>& streams, const io::SegmentOrigin& origin,
                             int normalized_frames);

/// Where one synthesised stream goes: `bvh` ("-" = standard output) and its JSON record
/// (`record`; default `<bvh minus .bvh>.json`, none for standard output). A BVH or record
/// that exists and was not written by synth (no synthesis record beside it) is replaced only
/// with `force`.
struct SynthesisTarget {
  std::string bvh;
  std::string record;
  bool force = false;
};

/// Synthesises one stream of `session` to `target`. Throws std::invalid_argument for a bad
/// request (behavior or primitive out of range), io::ParseError naming a file it will not
/// replace, and io::ArchiveError when the session has no vocabulary.
SynthesizedFile synthesize_to_file(const io::ArchiveReader& archive, const std::string& session,
                                   const SynthesisOptions& options, const SynthesisTarget& target);

/// One stream per behavior of `session` into `directory/<session>/behavior_<b>.bvh`.
std::vector<SynthesizedFile> synthesize_every_behavior(const io::ArchiveReader& archive, const std::string& session,
                                                       const SynthesisOptions& options, const std::string& directory,
                                                       bool force = false);

/// The stamp a session's synthesised motion carries: synth parameters over the vocabulary's stamp.
io::StageStamp synth_stamp(const io::ArchiveReader& archive, const std::string& session, const io::Config& config);

/// True when `directory/<session>/synth.json` (the manifest, written after every file of
/// the session) records exactly `stamp`.
bool synthesis_is_current(const std::string& directory, const std::string& session, const io::StageStamp& stamp);

/// The synth stage for one session, as `run` does it: every behavior (synth.every_behavior)
/// or one behavior drawn from the seed, into `directory/<session>/`, replacing what was
/// there, then the manifest. Throws like synthesize_to_file.
std::vector<SynthesizedFile> synthesize_session(const io::ArchiveReader& archive, const std::string& session,
                                                const io::Config& config, const std::string& directory,
                                                const io::StageStamp& stamp);

/// The JSON record of a synthesis (behavior, stop reason, pieces with frame ranges).
nlohmann::json synthesis_record(const std::string& session, const Synthesis& synthesis,
                                const SynthesisOptions& options);

}  // namespace mv::jobs
