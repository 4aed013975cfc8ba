#pragma once
// The report's HTML pages: the index (provenance, a table of sessions) and one page per
// session (player, timelines, Fig. 3 and Fig. 4 style plots, transition graphs). Pages
// use only relative links and classic scripts, so they open from file:// with no server.

#include <string>

#include "io/report/report_model.hpp"

namespace mv::io::report {

/// Files every page links to, relative to the report directory.
inline constexpr const char* kStylesheet = "assets/report.css";
inline constexpr const char* kPlayerScript = "assets/player.js";
inline constexpr const char* kThreeBundle = "assets/three-player.js";

std::string index_html(const Report& report);
std::string session_html(const Report& report, const SessionReport& session);

}  // namespace mv::io::report
