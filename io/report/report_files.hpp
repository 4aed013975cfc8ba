#pragma once
// Writing a report directory: index.html, one page per session, report.json, every plot
// as its own .svg, the stylesheet and player script (compiled into the binary), and the
// three.js bundle when one was found.

#include <string>
#include <string_view>

#include "io/report/report_model.hpp"

namespace mv::io::report {

/// A file-name-safe form of a session or stream name (letters, digits, '.', '-', '_').
std::string file_stem(std::string_view name);

/// Writes a BVH text as a classic script that sets window.MV_BVH[key] (pages opened from
/// file:// may load scripts but not fetch files).
void write_bvh_script(const std::string& path, const std::string& key, std::string_view bvh_text);

/// Writes `text` to `path` through a temporary file renamed into place. Throws
/// std::runtime_error naming the path on failure.
void write_text_file(const std::string& path, std::string_view text);

/// Writes the pages, plots, report.json and assets of `report` into `dir` (created when
/// missing). `three_bundle` is the path of three-player.js, copied when `report.player_available`.
void write_report_files(const Report& report, const std::string& dir, const std::string& three_bundle);

/// The stylesheet and the player script, as compiled in from io/report/assets/.
std::string_view report_stylesheet();
std::string_view report_player_script();

}  // namespace mv::io::report
