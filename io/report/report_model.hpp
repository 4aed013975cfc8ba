#pragma once
// What a report shows, as plain values: jobs/report fills it from the archive (and forward
// kinematics), io/report turns it into SVG, HTML and report.json. Every number drawn on a
// page is a field here, so report.json can carry all of them.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mv::io::report {

/// Provenance of the run that produced the archive (/runs/<run_id>); `recorded` false
/// when the archive holds no run.
struct RunProvenance {
  bool recorded = false;
  std::string run_id;
  std::string config;
  std::string config_hash;
  std::string tool_version;
  std::string started;
  std::string finished;
  std::int64_t threads = 0;
  /// Whole-run wall time of each stage that recorded one, seconds, in pipeline order.
  std::vector<std::pair<std::string, double>> stage_seconds;
};

struct StreamEntry {
  std::string name;
  std::string source_path;
  int frames = 0;
  double fps = 0.0;
};

/// One segment in session order.
struct SegmentEntry {
  int stream = 0;
  /// Half-open frame range of its stream.
  int start = 0;
  int end = 0;
  int primitive = -1;
  int behavior = -1;
};

/// A path of one hand, root-frame Cartesian positions (skeleton units), one per frame.
using Path = std::vector<std::array<double, 3>>;

/// Left and right hand paths of one motion (an exemplar or an interpolated sample).
struct HandPaths {
  Path left;
  Path right;
};

struct PrimitiveEntry {
  /// Segment indices of the exemplars.
  std::vector<int> exemplars;
  /// Bounding box of the exemplars in the first embedding (per dimension).
  std::vector<double> box_min;
  std::vector<double> box_max;
  int sample_count = 0;
  /// Samples that differ (one for a one-exemplar primitive).
  int distinct_samples = 0;
  double mean_exemplar_duration_s = 0.0;
  /// Hand paths drawn (capped: see SessionReport::caps).
  std::vector<HandPaths> exemplar_paths;
  std::vector<HandPaths> sample_paths;
};

struct BehaviorEntry {
  /// Component primitives, increasing.
  std::vector<int> components;
  int segment_count = 0;
};

/// A motion the 3D player can play. Its BVH text lives in a classic script (file:// pages
/// cannot fetch files) that sets window.MV_BVH[key].
struct PlayerSource {
  /// "segment", "sample" or "synth".
  std::string kind;
  std::string label;
  std::string key;
  /// Script path relative to the session page.
  std::string script;
  /// Frame range to play, half-open; end = -1 plays to the last frame.
  int start_frame = 0;
  int end_frame = -1;
  /// A downloadable .bvh beside the script (relative to the page), or empty.
  std::string bvh_file;
};

/// One pass's label-free choice (derive.auto) as the vocabulary's summary records it.
struct PassEvidence {
  std::vector<int> k;                        // candidates tried
  std::vector<double> geodesic_correlation;  // with the next candidate's geodesics (NaN: none)
  int chosen_k = 0;
  std::vector<double> residual_variance;  // at 1, 2, ... dimensions
  int chosen_dims = 0;
  std::vector<double> separations;  // relative separations tried
  std::vector<int> clusters;        // cluster count at each
  /// The label-free scores the separation was chosen by, over `separations` (name, values).
  std::vector<std::pair<std::string, std::vector<double>>> scores;
  double chosen_separation = 0.0;
};

struct SelectionEvidence {
  PassEvidence primitives;
  PassEvidence behaviors;
};

/// One derive parameter a step away from the value the vocabulary was derived with, derived
/// again: cluster counts, and the stability (ARI) of its labels against the stored ones.
struct SensitivityRow {
  std::string parameter;
  double base_value = 0.0;
  double value = 0.0;
  int primitives = 0, primitive_singletons = 0;
  int behaviors = 0, behavior_singletons = 0;
  double primitive_stability = 0.0;
  double behavior_stability = 0.0;
};

struct SessionReport {
  std::string name;
  /// File name of the session page, relative to the report directory.
  std::string page;
  std::string profile;
  std::vector<StreamEntry> streams;
  double duration_s = 0.0;
  std::int64_t frames = 0;
  bool has_segments = false;
  bool has_vocabulary = false;
  std::vector<SegmentEntry> segments;
  Eigen::MatrixXd embedding1;
  Eigen::MatrixXd embedding2;
  int primitive_count = 0;
  int behavior_count = 0;
  std::vector<PrimitiveEntry> primitives;
  std::vector<BehaviorEntry> behaviors;
  /// How the behaviors were grouped: "second_pass" (the second embedding's clusters) or
  /// "transitions" (communities of the primitive transition graph).
  std::string behavior_grouping = "second_pass";
  Eigen::MatrixXi transition_counts;
  Eigen::MatrixXd transitions;
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> valid;
  /// With derive.auto: what was chosen and the curves it was chosen from.
  std::optional<SelectionEvidence> selection;
  /// Each derive parameter one step either side (empty when left out for the session's size).
  std::vector<SensitivityRow> sensitivity;
  /// Joints whose paths are drawn (from the skeleton profile's arms); empty when unknown.
  std::string left_hand;
  std::string right_hand;
  std::vector<PlayerSource> player;
  /// Per-stage wall times of this session in the recorded run, seconds.
  std::vector<std::pair<std::string, double>> stage_seconds;
  /// What was left out to keep the page light ("hand paths: 20 of 200 samples per primitive").
  std::vector<std::string> caps;
};

struct Report {
  std::string archive_path;
  std::string tool_version;
  RunProvenance run;
  std::vector<SessionReport> sessions;
  /// Relative path (from a session page) of the three.js bundle; empty when unavailable.
  bool player_available = false;
  /// Why the player is missing (shown on the pages).
  std::string player_missing_reason;
};

}  // namespace mv::io::report
