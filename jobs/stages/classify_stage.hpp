#pragma once
// Out-of-sample classification of new takes against an archive's vocabulary (global or a
// session's): each file is segmented with the parameters the archive's sessions were
// segmented with, its segments are placed in the vocabulary's primitive embedding (the
// graph rebuilt with the parameters the vocabulary was derived with, both read from the
// stored stamps) and assigned to primitives (engine/vocab/classify.hpp).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/vocab/classify.hpp"
#include "io/archive/archive.hpp"

namespace mv::jobs {

struct ClassifyRequest {
  /// "_global" (the default) or a session name.
  std::string vocabulary = "_global";
  std::vector<std::string> inputs;
  /// ASF skeleton and frame rate for AMC inputs.
  std::string asf;
  double amc_fps = 120.0;
};

struct ClassifiedSegment {
  int start = 0;  // frames of the input, half-open
  int end = 0;
  PrimitiveAssignment assignment;
  /// RMS difference to the nearest archived segment over its frames and DOFs, degrees: how
  /// new this motion is to the archive.
  double nearest_rms_deg = 0.0;
};

struct ClassifiedFile {
  std::string input;
  double frame_time_s = 0.0;
  std::vector<ClassifiedSegment> segments;
  /// Why the file was not classified; empty when it was.
  std::string error;
};

struct ClassifyResult {
  std::string vocabulary;
  int primitive_count = 0;
  Eigen::Index archived_segments = 0;
  std::vector<ClassifiedFile> files;

  nlohmann::json ToJson() const;
};

/// Classifies every input; a file that cannot be read or segmented gets its `error` and
/// the others go on. Throws std::invalid_argument when the vocabulary is missing or cannot
/// be extended (e.g. derived with the phase-space metric), ArchiveError when it is damaged.
ClassifyResult classify_files(const io::ArchiveReader& archive, const ClassifyRequest& request);

}  // namespace mv::jobs
