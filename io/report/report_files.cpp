#include "io/report/report_files.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/report/assets.hpp"
#include "io/report/pages.hpp"
#include "io/report/plots.hpp"
#include "io/report/report_json.hpp"

namespace mv::io::report {

namespace fs = std::filesystem;

std::string file_stem(std::string_view name) {
  std::string out;
  for (const char c : name) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                      c == '_' || (c == '.' && !out.empty());
    out += safe ? c : '_';
  }
  return out.empty() ? "_" : out;
}

void write_text_file(const std::string& path, std::string_view text) {
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const fs::path temporary = target.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out.flush()) throw std::runtime_error("cannot write " + temporary.string());
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) throw std::runtime_error("cannot rename " + temporary.string() + " to " + path + ": " + error.message());
}

void write_bvh_script(const std::string& path, const std::string& key, std::string_view bvh_text) {
  // A JSON-style string literal: BVH text is ASCII, so escaping \, ", and line ends is enough.
  std::string script = "(window.MV_BVH = window.MV_BVH || {})[\"" + key + "\"] = \"";
  script.reserve(script.size() + bvh_text.size() + bvh_text.size() / 8 + 8);
  for (const char c : bvh_text) {
    switch (c) {
      case '\\':
        script += "\\\\";
        break;
      case '"':
        script += "\\\"";
        break;
      case '\n':
        script += "\\n";
        break;
      case '\r':
        break;
      case '\t':
        script += "\\t";
        break;
      default:
        script += c;
    }
  }
  script += "\";\n";
  write_text_file(path, script);
}

std::string_view report_stylesheet() { return assets::report_css(); }
std::string_view report_player_script() { return assets::player_js(); }

void write_report_files(const Report& report, const std::string& dir, const std::string& three_bundle) {
  const fs::path root(dir);
  fs::create_directories(root / "assets");
  write_text_file((root / kStylesheet).string(), report_stylesheet());
  write_text_file((root / kPlayerScript).string(), report_player_script());
  if (report.player_available) {
    fs::copy_file(three_bundle, root / kThreeBundle, fs::copy_options::overwrite_existing);
  } else {
    fs::remove(root / kThreeBundle);
  }
  write_text_file((root / "index.html").string(), index_html(report));
  for (const SessionReport& s : report.sessions) {
    write_text_file((root / s.page).string(), session_html(report, s));
    // Each plot also as a file of its own, for papers and slides.
    const fs::path plots = root / "plots" / file_stem(s.name);
    write_text_file((plots / "timeline-primitive.svg").string(), timeline_svg(s, false));
    write_text_file((plots / "timeline-behavior.svg").string(), timeline_svg(s, true));
    write_text_file((plots / "embedding-links.svg").string(), embedding_links_svg(s));
    write_text_file((plots / "primitive-clusters.svg").string(), primitive_clusters_svg(s));
    write_text_file((plots / "behavior-hierarchy.svg").string(), behavior_hierarchy_svg(s));
    for (int p = 0; p < static_cast<int>(s.primitives.size()); ++p) {
      write_text_file((plots / ("hands-p" + std::to_string(p) + ".svg")).string(), hand_paths_svg(s, p));
    }
    for (int b = 0; b < static_cast<int>(s.behaviors.size()); ++b) {
      write_text_file((plots / ("transitions-b" + std::to_string(b) + ".svg")).string(), transition_graph_svg(s, b));
    }
  }
  write_text_file((root / "report.json").string(), report_json(report).dump(1) + "\n");
}

}  // namespace mv::io::report
