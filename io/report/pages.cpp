#include "io/report/pages.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "io/report/plots.hpp"
#include "io/report/selection_plots.hpp"
#include "io/report/svg.hpp"

namespace mv::io::report {

namespace {

std::string head(const std::string& title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n"
      "<link rel=\"stylesheet\" href=\"{}\">\n</head>\n<body>\n",
      xml_escape(title), kStylesheet);
}

std::string seconds(double s) { return fmt::format("{:.2f}", s); }

// How the vocabulary moves one step either side of each parameter (label-free).
std::string sensitivity_section(const SessionReport& s) {
  std::string out =
      "<section id=\"sensitivity\"><h2>Sensitivity</h2>\n<p class=\"muted\">Each derive parameter one step either "
      "side of the value this vocabulary was derived with (k ± 1; c_ctn, c_atn × or ÷ 2; separations × or ÷ 1.5), the "
      "session derived again: its clusters, and the stability of its labels (ARI against this vocabulary's; 1 = "
      "unchanged). With labels, <code>motionvocab evaluate --sensitivity</code> adds the scores.</p>\n"
      "<table class=\"grid\" id=\"sensitivity-table\">\n<thead><tr><th>parameter</th><th>derived with</th><th>step</th>"
      "<th>primitives (singletons)</th><th>behaviors (singletons)</th><th>primitive stability</th>"
      "<th>behavior stability</th></tr></thead>\n<tbody>\n";
  for (const SensitivityRow& r : s.sensitivity) {
    out += fmt::format(
        "<tr><td><code>{}</code></td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{} ({})</td>"
        "<td class=\"n\">{} ({})</td><td class=\"n\">{:.3f}</td><td class=\"n\">{:.3f}</td></tr>\n",
        xml_escape(r.parameter), fmt::format("{:.4g}", r.base_value), fmt::format("{:.4g}", r.value), r.primitives,
        r.primitive_singletons, r.behaviors, r.behavior_singletons, r.primitive_stability, r.behavior_stability);
  }
  return out + "</tbody>\n</table>\n</section>\n";
}

std::string stage_times(const std::vector<std::pair<std::string, double>>& times) {
  if (times.empty()) return "<span class=\"muted\">—</span>";
  std::string out;
  for (const auto& [stage, s] : times)
    out += fmt::format("{}{} {} s", out.empty() ? "" : ", ", xml_escape(stage), seconds(s));
  return out;
}

std::string player_section(const Report& report, const SessionReport& s) {
  std::string out = "<section id=\"player-section\">\n<h2>Player</h2>\n";
  if (!report.player_available) {
    out += "<p id=\"player-missing\" class=\"note\">The 3D player is not available: " +
           xml_escape(report.player_missing_reason) + " The plots below do not need it.</p>\n</section>\n";
    return out;
  }
  if (s.player.empty()) return out + "<p class=\"note\">Nothing to play in this session.</p>\n</section>\n";
  out +=
      "<div id=\"player\">\n<div id=\"player-view\"></div>\n<div class=\"controls\">\n"
      "<label>motion <select id=\"player-source\">";
  std::string group;
  for (std::size_t i = 0; i < s.player.size(); ++i) {
    const PlayerSource& p = s.player[i];
    const std::string name = p.kind == "segment"  ? "Source segments"
                             : p.kind == "sample" ? "Primitive samples"
                                                  : "Synthesised streams";
    if (name != group) {
      if (!group.empty()) out += "</optgroup>";
      out += "<optgroup label=\"" + name + "\">";
      group = name;
    }
    out += fmt::format("<option value=\"{}\">{}</option>", i, xml_escape(p.label));
  }
  out +=
      "</optgroup></select></label>\n"
      "<button id=\"player-play\" type=\"button\">Pause</button>\n"
      "<input id=\"player-scrub\" type=\"range\" min=\"0\" max=\"0\" step=\"1\" value=\"0\" aria-label=\"frame\">\n"
      "<label>speed <select id=\"player-speed\"><option value=\"0.25\">0.25×</option><option "
      "value=\"0.5\">0.5×</option>"
      "<option value=\"1\" selected>1×</option><option value=\"2\">2×</option></select></label>\n"
      "<span id=\"frame-counter\" data-frame=\"-1\">frame –</span>\n"
      "<a id=\"player-download\" href=\"#\" hidden>download BVH</a>\n"
      "</div>\n<p id=\"player-status\" class=\"muted\">starting…</p>\n"
      "<p class=\"muted small\">Drag to orbit, scroll to zoom, right-drag to pan. Source segments play their frames of "
      "the "
      "stream; samples and synthesised streams hold every channel outside the vocabulary at the session's mean pose, "
      "so "
      "they perform in place.</p>\n</div>\n";
  nlohmann::json sources = nlohmann::json::array();
  for (const PlayerSource& p : s.player) {
    sources.push_back({{"kind", p.kind},
                       {"label", p.label},
                       {"key", p.key},
                       {"script", p.script},
                       {"start", p.start_frame},
                       {"end", p.end_frame},
                       {"bvh", p.bvh_file}});
  }
  // </script> cannot appear in the JSON text: labels are escaped by dump's ensure_ascii
  // and '/' never starts "</" after we replace it.
  std::string json = sources.dump(-1, ' ', true);
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at)) json.replace(at, 2, "<\\/");
  out += "<script>window.MV_PLAYER = {sources: " + json + "};</script>\n";
  out += fmt::format("<script src=\"{}\"></script>\n<script src=\"{}\"></script>\n", kThreeBundle, kPlayerScript);
  return out + "</section>\n";
}

bool has_source(const SessionReport& s, const std::string& key) {
  for (const PlayerSource& p : s.player) {
    if (p.key == key) return true;
  }
  return false;
}

std::string figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + caption + "</figcaption></figure>\n";
}

}  // namespace

std::string index_html(const Report& report) {
  std::string out = head("motionvocab report");
  out += "<header><h1>motionvocab report</h1><p class=\"muted\">archive <code>" + xml_escape(report.archive_path) +
         "</code> · " + xml_escape(report.tool_version) + "</p></header>\n<main>\n";
  out += "<section id=\"provenance\"><h2>Run</h2>\n";
  const RunProvenance& run = report.run;
  if (!run.recorded) {
    out +=
        "<p id=\"no-run\" class=\"note\">No run recorded: this archive was built by individual commands (ingest, "
        "segment, derive), not by <code>motionvocab run</code>, so there is no configuration or timing to show.</p>\n";
  } else {
    out += "<table class=\"kv\">\n";
    auto row = [&](const char* key, const std::string& value) {
      out += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", key, value);
    };
    row("run", "<code>" + xml_escape(run.run_id) + "</code>");
    row("tool version", xml_escape(run.tool_version));
    row("config hash", "<code>" + xml_escape(run.config_hash) + "</code>");
    row("threads", std::to_string(run.threads));
    row("started", xml_escape(run.started));
    row("finished", xml_escape(run.finished));
    row("stage wall times", stage_times(run.stage_seconds));
    out += "</table>\n<details><summary>configuration</summary><pre>" + xml_escape(run.config) + "</pre></details>\n";
  }
  out +=
      "</section>\n<section id=\"sessions\"><h2>Sessions</h2>\n<table class=\"grid\" id=\"session-table\">\n"
      "<thead><tr><th>session</th><th>streams</th><th>frames</th><th>duration (s)</th><th>segments</th>"
      "<th>primitives</th><th>behaviors</th><th>stage times</th></tr></thead>\n<tbody>\n";
  for (const SessionReport& s : report.sessions) {
    out += fmt::format(
        "<tr><td><a href=\"{}\">{}</a></td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>"
        "<td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td></tr>\n",
        xml_escape(s.page), xml_escape(s.name), s.streams.size(), s.frames, seconds(s.duration_s),
        s.has_segments ? std::to_string(s.segments.size()) : "—",
        s.has_vocabulary ? std::to_string(s.primitive_count) : "—",
        s.has_vocabulary ? std::to_string(s.behavior_count) : "—", stage_times(s.stage_seconds));
  }
  out += "</tbody></table>\n";
  if (!report.player_available) {
    out += "<p class=\"note\">3D player not available: " + xml_escape(report.player_missing_reason) + "</p>\n";
  }
  out += "<p class=\"muted\">Every number on these pages is in <a href=\"report.json\">report.json</a>.</p>\n";
  out += "</section>\n</main>\n</body>\n</html>\n";
  return out;
}

std::string session_html(const Report& report, const SessionReport& s) {
  std::string out = head("motionvocab · " + s.name);
  out += "<header><p><a href=\"index.html\">← all sessions</a></p><h1>Session " + xml_escape(s.name) + "</h1>\n";
  out += fmt::format(
      "<p class=\"muted\">{} streams · {} frames · {} s · {} segments · {} primitives · {} behaviors · skeleton "
      "profile "
      "{}</p></header>\n<main>\n",
      s.streams.size(), s.frames, seconds(s.duration_s), s.segments.size(), s.primitive_count, s.behavior_count,
      s.profile.empty() ? "—" : xml_escape(s.profile));
  if (!s.caps.empty()) {
    out += "<ul class=\"note\" id=\"caps\">";
    for (const std::string& cap : s.caps) out += "<li>" + xml_escape(cap) + "</li>";
    out += "</ul>\n";
  }
  out +=
      "<nav class=\"toc\"><a href=\"#player-section\">player</a> · <a href=\"#timeline\">timeline</a> · "
      "<a href=\"#embedding\">embedding</a> · <a href=\"#primitives\">primitives</a> · <a "
      "href=\"#behaviors\">behaviors</a>" +
      std::string(s.selection ? " · <a href=\"#selection\">selection</a>" : "") +
      std::string(s.sensitivity.empty() ? "" : " · <a href=\"#sensitivity\">sensitivity</a>") + "</nav>\n";
  out += player_section(report, s);

  out += "<section id=\"timeline\"><h2>Segment timeline</h2>\n";
  out += figure(timeline_svg(s, false), "Each segment over its stream, coloured by primitive (hover for details).");
  out += figure(timeline_svg(s, true), "The same segments coloured by behavior.");
  out += "</section>\n";

  out += "<section id=\"embedding\"><h2>Embeddings</h2>\n<div class=\"row\">\n";
  out += figure(embedding_links_svg(s),
                "First spatio-temporal Isomap embedding, one point per segment, lines joining temporally consecutive "
                "segments (cf. paper Fig. 4 top left).");
  out += figure(primitive_clusters_svg(s),
                "Primitive feature groups with their bounding boxes in the first embedding (cf. Fig. 4 top right).");
  out += "</div>\n";
  out +=
      figure(behavior_hierarchy_svg(s),
             s.behavior_grouping == "transitions"
                 ? "Behaviors (communities of the primitive transition graph, derive.behavior_grouping: transitions) "
                   "above the primitives they are made of (cf. Fig. 4 bottom left)."
             : s.behavior_grouping == "regimes"
                 ? "Behaviors (regimes of the segments' whole-body statistics in time, derive.behavior_grouping: "
                   "regimes) above the primitives their segments belong to."
                 : "Behaviors (second embedding's clusters) above the primitives they are made of (cf. Fig. 4 bottom "
                   "left).");
  out += "</section>\n";
  if (s.selection) {
    out += "<section id=\"selection\"><h2>Label-free selection (derive.auto)</h2>\n";
    out += figure(selection_svg(s, false),
                  "Primitive pass: k (smallest connected, geodesics stable against the next k), dimensions (residual-"
                  "variance elbow), relative separation (largest agreement of consecutive segments' primitives with "
                  "their successors'; hover for cluster counts).");
    out += figure(selection_svg(s, true),
                  "Behavior pass: k and the residual variance as above; dimensions and relative separation together, "
                  "by the largest score = sequence modularity × stability³ (stability: ARI against perturbed copies).");
    out += "</section>\n";
  }

  if (!s.sensitivity.empty()) out += sensitivity_section(s);

  out += "<section id=\"primitives\"><h2>Primitives</h2>\n";
  if (!s.left_hand.empty()) {
    out += "<p class=\"muted\">Cartesian paths of the " + xml_escape(s.left_hand) + " and " + xml_escape(s.right_hand) +
           " joints in the root's frame (x across, y up), by forward kinematics on the session's skeleton; coloured: "
           "exemplars, thin grey: interpolated samples; a dot marks each start (cf. paper Fig. 3).</p>\n";
  }
  out += "<div class=\"cards\">\n";
  for (int p = 0; p < static_cast<int>(s.primitives.size()); ++p) {
    const PrimitiveEntry& m = s.primitives[p];
    out += fmt::format(
        "<div class=\"card\" id=\"primitive-{}\"><h3><span class=\"swatch\" style=\"background:{}\"></span>"
        "Primitive {}</h3><p class=\"muted\">{} exemplars · mean duration {} s · {}",
        p, category_color(p), p, m.exemplars.size(), seconds(m.mean_exemplar_duration_s),
        m.distinct_samples < m.sample_count
            ? fmt::format("{} distinct of {} samples", m.distinct_samples, m.sample_count)
            : fmt::format("{} samples", m.sample_count));
    if (report.player_available && has_source(s, fmt::format("sample-p{}-s0", p))) {
      out += fmt::format(" · <button type=\"button\" class=\"play\" data-play=\"sample-p{}-s0\">play a sample</button>",
                         p);
    }
    out += "</p>" + hand_paths_svg(s, p) + "</div>\n";
  }
  out += "</div>\n</section>\n";

  out += "<section id=\"behaviors\"><h2>Behaviors</h2>\n<div class=\"cards\">\n";
  for (int b = 0; b < static_cast<int>(s.behaviors.size()); ++b) {
    const BehaviorEntry& be = s.behaviors[b];
    std::string components;
    for (const int c : be.components) components += (components.empty() ? "P" : ", P") + std::to_string(c);
    out += fmt::format(
        "<div class=\"card\" id=\"behavior-{}\"><h3><span class=\"swatch\" style=\"background:{}\"></span>Behavior "
        "{}</h3>"
        "<p class=\"muted\">{} segments · components {}",
        b, category_color(b), b, be.segment_count, components);
    if (report.player_available && has_source(s, fmt::format("synth-behavior_{}", b))) {
      out += fmt::format(
          " · <button type=\"button\" class=\"play\" data-play=\"synth-behavior_{}\">play synthesised</button>", b);
    }
    out += "</p>" + transition_graph_svg(s, b) + "</div>\n";
  }
  out +=
      "</div>\n</section>\n</main>\n<footer class=\"muted\">motionvocab · numbers in <a "
      "href=\"report.json\">report.json</a>"
      "</footer>\n</body>\n</html>\n";
  return out;
}

}  // namespace mv::io::report
