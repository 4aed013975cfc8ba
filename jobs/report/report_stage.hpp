#pragma once
// The report stage: reads an archive (streams, segmentations, vocabularies, the last
// recorded run) and the synthesised BVH beside it, computes what the figures show (hand
// paths by forward kinematics on each session's skeleton, player motions as BVH), and
// writes a static report directory through io/report.

#include <string>
#include <vector>

#include "io/archive/archive.hpp"

namespace mv::jobs {

struct ReportOptions {
  /// Synthesised streams: <synth_dir>/<session>/*.bvh with a .json record beside each.
  /// Empty: <archive's directory>/synth when it exists.
  std::string synth_dir;
  /// three-player.js to copy into the report; empty: found beside the binary (three_bundle.hpp).
  std::string three_bundle;
  /// Extra skeleton profile files (the config's segment.profiles), before the built-in ones.
  std::vector<std::string> profiles;
  /// Hand paths drawn per primitive (exemplars, interpolated samples).
  int max_path_exemplars = 12;
  int max_path_samples = 12;
  /// Points kept of each drawn path (evenly spaced frames).
  int path_points = 48;
  /// Samples per primitive the player offers (each written as BVH).
  int player_samples = 3;
  /// Source segments the player lists per session.
  int max_player_segments = 300;
  /// Frames of a stream written for the player (longer streams are cut, and the page says so).
  int max_player_stream_frames = 36000;
  /// Sessions up to this many segments get the sensitivity table (each derive parameter one
  /// step either side: 14 derivations); larger ones are left out and the page says so.
  int max_sensitivity_segments = 2000;
  /// "motionvocab 0.1.0", shown on the pages.
  std::string tool_version;
};

struct ReportSummary {
  std::string directory;
  std::string index_html;
  std::string report_json;
  int sessions = 0;
  bool player = false;
  /// Things left out or not found (also shown on the pages).
  std::vector<std::string> notes;
};

/// Writes the report of every session of `archive` into `out_dir`. Sessions without
/// segments or a vocabulary get a page saying which stage to run. Throws io::ArchiveError
/// for an unreadable archive, std::runtime_error when a file cannot be written.
ReportSummary write_report(const io::ArchiveReader& archive, const std::string& out_dir, const ReportOptions& options);

}  // namespace mv::jobs
