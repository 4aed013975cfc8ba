# Writes a C++ source holding the text of io/report/assets/{report.css,player.js}.
# Run as: cmake -DASSET_DIR=... -DOUTPUT=... -P embed_report_assets.cmake
file(READ ${ASSET_DIR}/report.css css)
file(READ ${ASSET_DIR}/player.js js)
file(WRITE ${OUTPUT}.tmp "// Generated from io/report/assets/ by cmake/embed_report_assets.cmake. Do not edit.
#include \"io/report/assets.hpp\"

namespace mv::io::report::assets {

std::string_view report_css() {
  static constexpr std::string_view text = R\"mvasset(${css})mvasset\";
  return text;
}

std::string_view player_js() {
  static constexpr std::string_view text = R\"mvasset(${js})mvasset\";
  return text;
}

}  // namespace mv::io::report::assets
")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
