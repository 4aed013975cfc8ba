#pragma once
// Where the report player's three.js bundle (three-player.js, built from web/ by CMake) is
// found at run time.

#include <string>

namespace mv::jobs {

struct ThreeBundle {
  /// Path of the bundle, empty when none was found.
  std::string path;
  /// Where it was looked for, when not found (shown on the report pages).
  std::string missing_reason;
};

/// `explicit_path` when given (it must exist); else $MOTIONVOCAB_THREE_BUNDLE; else
/// share/motionvocab/three-player.js beside the running binary or in its ../share.
ThreeBundle find_three_bundle(const std::string& explicit_path);

}  // namespace mv::jobs
