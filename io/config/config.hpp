#pragma once
// Experiment configs (YAML). The config maps one to one onto the engine's option structs;
// its schema is written once (config_schema.hpp) and drives reading, validation, the
// canonical text whose hash keys resumable stages, and `config --print-defaults`
// (which is configs/default.yaml).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/segment/segmentation.hpp"
#include "engine/synth/synthesis.hpp"
#include "engine/vocab/vocabulary.hpp"

namespace mv::io {

/// How `inputs` are grouped into sessions.
enum class SessionGrouping {
  /// Every file is its own session named by its stem.
  per_file,
  /// All files of a directory form one session named by the directory.
  per_directory,
  /// Files whose names match `session_pattern` share the session named by its first group.
  per_pattern,
};

struct IngestConfig {
  /// Files or directories (all *.bvh / *.amc below) to ingest; `run --input` replaces them.
  std::vector<std::string> inputs;
  SessionGrouping grouping = SessionGrouping::per_file;
  /// ECMAScript regex applied to file stems for per_pattern; group 1 names the session.
  std::string session_pattern = "^([^_]+)_";
  /// ASF skeleton for AMC files that have no single .asf beside them.
  std::string asf;
  /// Frame rate recorded for AMC files (they carry none): the CMU database's 120 Hz.
  double amc_fps = 120.0;
};

struct SegmentConfig {
  SegmentOptions options;
  /// Extra skeleton profile files, tried before the built-in ones.
  std::vector<std::string> profiles;
  /// CSV of manual boundaries (session,start_frame,end_frame[,label]) for method manual.
  std::string manual_labels;
};

struct SynthConfig {
  /// The engine's options with seams blended over 8 frames, synthesis going on past the
  /// paper's dead ends (SynthesisOptions::strict off) and the feet planted;
  /// configs/paper.yaml has the paper's.
  SynthesisOptions options = [] {
    SynthesisOptions o;
    o.blend_frames = 8;
    o.strict = false;
    o.plant_feet = true;
    return o;
  }();
  /// Synthesise one stream for every behavior of every session (else one random behavior).
  bool every_behavior = true;
};

/// The global vocabulary over every session of an archive (`derive --global`).
struct GlobalConfig {
  /// `run`: derive the global vocabulary once every session is through. Not a parameter of
  /// the vocabulary (it is left out of the stage stamp).
  bool enabled = false;
  /// auto (by size: exact, then blockwise, then landmark), exact, blockwise or landmark.
  GeodesicMethod method = GeodesicMethod::automatic;
  /// auto: exact for N <= exact_max_points segments (N x N floats in memory).
  int exact_max_points = 20000;
  /// auto: blockwise for N <= blockwise_max_points (N x N floats on disk), landmark above.
  int blockwise_max_points = 60000;
  /// Sources per block of the shortest paths (blockwise) and per wave (exact).
  int block_rows = 64;
  /// Landmarks (landmark method).
  int landmarks = 500;
  /// Seed of the first landmark.
  std::uint64_t landmark_seed = 1;
  /// Directory of the blockwise scratch file and of the kept geodesics; "" = beside the archive.
  std::string scratch_dir;
  /// Keep the primitive pass's geodesics (N x N floats, <archive>.global-geodesics.h5) so
  /// that the next global derive after sessions are appended updates them instead of
  /// recomputing all pairs (jobs/stages/global_primitive_pass.hpp). Not with landmark.
  bool incremental = false;

  /// Applies the method settings to every embedding of `options` (both passes, the regimes).
  void apply(VocabularyOptions& options) const;
  std::string Validate() const;
};

struct Config {
  IngestConfig ingest;
  SegmentConfig segment;
  /// The engine's options with behaviors grouped as regimes: the best label-free reading on
  /// the labelled takes (docs/quality.md). The engine's own default stays the paper's.
  VocabularyOptions derive = [] {
    VocabularyOptions o;
    o.behavior_grouping = BehaviorGrouping::regimes;
    return o;
  }();
  GlobalConfig global;
  SynthConfig synth;
  /// Output directory of `run`: holds archive.h5, synthesised motion and the report.
  std::string output = "out";
  /// Worker threads; 0 = all cores.
  int threads = 0;
  /// Sessions in flight at once in `run` (bounds memory).
  int max_sessions_in_flight = 2;
};

/// Parses and validates config text; `overrides` are "key.path=value" applied first.
/// Throws ConfigError naming the key path, what was expected and what was found.
Config parse_config(const std::string& yaml_text, const std::string& source,
                    const std::vector<std::string>& overrides = {});
/// Reads and parses a config file.
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

/// Every key with its default value and a comment: the text of configs/default.yaml.
std::string default_config_yaml();

/// The whole config as canonical YAML, without comments (what a run records as provenance:
/// the effective values after defaults and overrides, so a run can be repeated from it).
std::string config_yaml(const Config& config);

/// Canonical YAML of one stage's parameters ("segment", "derive", "synth"; "global" is
/// derive's parameters with the global section), without
/// comments: equal parameters give equal text, so its hash decides whether a stage reruns.
std::string stage_parameters_yaml(const Config& config, const std::string& stage);

}  // namespace mv::io
