#pragma once
// The report's own stylesheet and player script, compiled in from io/report/assets/ by
// cmake/embed_report_assets.cmake so that a report needs no files beside the binary
// (three.js itself is found at run time: jobs/report/three_bundle.hpp).

#include <string_view>

namespace mv::io::report::assets {

std::string_view report_css();
std::string_view player_js();

}  // namespace mv::io::report::assets
