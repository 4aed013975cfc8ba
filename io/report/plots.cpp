#include "io/report/plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "io/report/svg.hpp"

namespace mv::io::report {

namespace {

constexpr double kWide = 960.0;

std::string empty_plot(std::string_view id, std::string_view title, std::string_view message) {
  Svg svg(kWide, 60, id, title);
  svg.text(kWide / 2, 34, message, 13, "middle", "#777");
  return svg.str();
}

// Coordinate `d` of segment `i` of an embedding (0 when the embedding has fewer dimensions).
double coordinate(const Eigen::MatrixXd& e, Eigen::Index i, Eigen::Index d) { return d < e.cols() ? e(i, d) : 0.0; }

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(hi >= lo); }
};

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(at);
  return i + 1 < v.size() ? v[i] + (at - static_cast<double>(i)) * (v[i + 1] - v[i]) : v.back();
}

// The view of dimensions 1 and 2 of the first embedding: equal units on both axes (cluster
// shapes are not distorted), framing the bulk of the points. ST-Isomap places a few
// segments (joined components, rare motions) far out; framing them would squeeze every
// cluster into a corner, so points beyond Tukey's far-out fences (3 interquartile ranges
// past the quartiles) are pinned to the frame's edge and drawn hollow.
struct EmbeddingView {
  LinearScale x, y;
  double x_lo, x_hi, y_lo, y_hi;
  int outside = 0;
  bool pinned(double px, double py) const { return px < x_lo || px > x_hi || py < y_lo || py > y_hi; }
  std::pair<double, double> place(double px, double py) const {
    return {x(std::clamp(px, x_lo, x_hi)), y(std::clamp(py, y_lo, y_hi))};
  }
};

EmbeddingView embedding_view(const Eigen::MatrixXd& e, const PlotArea& area) {
  std::vector<double> xs, ys;
  for (Eigen::Index i = 0; i < e.rows(); ++i) {
    xs.push_back(coordinate(e, i, 0));
    ys.push_back(coordinate(e, i, 1));
  }
  auto range = [](const std::vector<double>& v) {
    // Tukey's far-out fences: three interquartile ranges beyond the quartiles.
    const double q1 = quantile(v, 0.25), q3 = quantile(v, 0.75), fence = 3 * std::max(q3 - q1, 1e-12);
    const auto [all_lo, all_hi] = std::minmax_element(v.begin(), v.end());
    return padded(std::max(*all_lo, q1 - fence), std::min(*all_hi, q3 + fence), 0.06);
  };
  auto [x0, x1] = range(xs);
  auto [y0, y1] = range(ys);
  EmbeddingView view;
  view.x_lo = x0, view.x_hi = x1, view.y_lo = y0, view.y_hi = y1;
  for (std::size_t i = 0; i < xs.size(); ++i) view.outside += view.pinned(xs[i], ys[i]);
  const double units_per_px = std::max((x1 - x0) / area.width, (y1 - y0) / area.height);
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  view.x =
      LinearScale{cx - 0.5 * units_per_px * area.width, cx + 0.5 * units_per_px * area.width, area.left, area.right()};
  view.y = LinearScale{cy - 0.5 * units_per_px * area.height, cy + 0.5 * units_per_px * area.height, area.bottom(),
                       area.top};
  // The frame is the whole plot area (wider than the data on one axis): pin at its edges.
  view.x_lo = view.x.domain_lo, view.x_hi = view.x.domain_hi, view.y_lo = view.y.domain_lo,
  view.y_hi = view.y.domain_hi;
  view.outside = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) view.outside += view.pinned(xs[i], ys[i]);
  return view;
}

void pinned_note(Svg& svg, const EmbeddingView& view, const PlotArea& area) {
  if (view.outside == 0) return;
  svg.text(area.right() - 4, area.top + 13,
           fmt::format("{} far segment{} pinned to the edge (hollow)", view.outside, view.outside == 1 ? "" : "s"),
           10.5, "end", "#666");
}

std::string segment_tooltip(const SessionReport& s, std::size_t i) {
  const SegmentEntry& seg = s.segments[i];
  return fmt::format("segment {} ({}, frames {}-{}): primitive {}, behavior {}", i, s.streams.at(seg.stream).name,
                     seg.start, seg.end, seg.primitive, seg.behavior);
}

std::vector<std::pair<std::string, std::string>> category_legend(const char* prefix, int count) {
  std::vector<std::pair<std::string, std::string>> items;
  for (int k = 0; k < count; ++k) items.emplace_back(fmt::format("{}{}", prefix, k), category_color(k));
  return items;
}

double legend_height(int count, double width) {
  const double per_row = std::max(1.0, std::floor(width / 40.0));
  return 17.0 * std::ceil(count / per_row) + 8.0;
}

}  // namespace

std::string timeline_svg(const SessionReport& s, bool by_behavior) {
  const char* id = by_behavior ? "timeline-behavior" : "timeline-primitive";
  const std::string title = by_behavior ? "Segments coloured by behavior" : "Segments coloured by primitive";
  if (s.segments.empty() || s.streams.empty()) return empty_plot(id, title, "no segments (run segment and derive)");
  const int count = by_behavior ? s.behavior_count : s.primitive_count;
  const double row = 28.0, gap = 8.0;
  const PlotArea area{140.0, 12.0, kWide - 160.0, static_cast<double>(s.streams.size()) * (row + gap) - gap};
  const double height = area.bottom() + 44 + legend_height(count, area.width);
  Svg svg(kWide, height, id, title);
  double longest = 0.0;
  for (const StreamEntry& stream : s.streams) longest = std::max(longest, stream.frames / std::max(stream.fps, 1e-9));
  const LinearScale x{0.0, longest, area.left, area.right()};
  for (const double t : nice_ticks(0.0, longest, 10)) {
    svg.line(x(t), area.top, x(t), area.bottom(), "#e6e6ec", 1.0);
    svg.text(x(t), area.bottom() + 16, format_number(t), 11, "middle", "#555");
  }
  svg.text(area.left + area.width / 2, area.bottom() + 34, "time in stream (s)", 12, "middle", "#333");
  for (std::size_t t = 0; t < s.streams.size(); ++t) {
    const double y = area.top + static_cast<double>(t) * (row + gap);
    const StreamEntry& stream = s.streams[t];
    std::string name = stream.name.size() > 20 ? stream.name.substr(0, 19) + "…" : stream.name;
    svg.text(area.left - 8, y + row / 2 + 4, name, 12, "end", "#333");
    svg.rect(area.left, y, x(stream.frames / stream.fps) - area.left, row, "#f0f0f4", "#d0d0d8");
  }
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const SegmentEntry& seg = s.segments[i];
    const double fps = s.streams.at(seg.stream).fps;
    const double y = area.top + seg.stream * (row + gap);
    const int label = by_behavior ? seg.behavior : seg.primitive;
    svg.rect(x(seg.start / fps), y, x(seg.end / fps) - x(seg.start / fps), row, category_color(label), "#ffffff", 0.6,
             1.0, segment_tooltip(s, i));
  }
  svg.legend(area.left, area.bottom() + 56, category_legend(by_behavior ? "B" : "P", count), area.width);
  return svg.str();
}

std::string embedding_links_svg(const SessionReport& s) {
  const char* id = "embedding-links";
  const char* title = "First embedding with temporal links";
  if (s.embedding1.rows() == 0) return empty_plot(id, title, "no vocabulary (run derive)");
  const PlotArea area{60.0, 14.0, 400.0, 360.0};
  Svg svg(475, 430, id, title);
  const EmbeddingView view = embedding_view(s.embedding1, area);
  svg.axes(area, view.x, view.y, "embedding dimension 1", "embedding dimension 2");
  const Eigen::MatrixXd& e = s.embedding1;
  for (Eigen::Index i = 0; i + 1 < e.rows(); ++i) {
    if (s.segments[i].stream != s.segments[i + 1].stream) continue;  // a sequence break
    const auto [x0, y0] = view.place(coordinate(e, i, 0), coordinate(e, i, 1));
    const auto [x1, y1] = view.place(coordinate(e, i + 1, 0), coordinate(e, i + 1, 1));
    svg.line(x0, y0, x1, y1, "#7a7f8c", 0.8, 0.55);
  }
  for (Eigen::Index i = 0; i < e.rows(); ++i) {
    const auto [px, py] = view.place(coordinate(e, i, 0), coordinate(e, i, 1));
    const std::string color = category_color(s.segments[i].primitive);
    if (view.pinned(coordinate(e, i, 0), coordinate(e, i, 1))) {
      svg.circle(px, py, 4.0, "#ffffff", color, segment_tooltip(s, static_cast<std::size_t>(i)));
    } else {
      svg.circle(px, py, 3.2, color, "#ffffff", segment_tooltip(s, static_cast<std::size_t>(i)));
    }
  }
  pinned_note(svg, view, area);
  return svg.str();
}

std::string primitive_clusters_svg(const SessionReport& s) {
  const char* id = "primitive-clusters";
  const char* title = "Primitive clusters with bounding boxes";
  if (s.embedding1.rows() == 0) return empty_plot(id, title, "no vocabulary (run derive)");
  const PlotArea area{60.0, 14.0, 400.0, 360.0};
  Svg svg(475, 430, id, title);
  const EmbeddingView view = embedding_view(s.embedding1, area);
  svg.axes(area, view.x, view.y, "embedding dimension 1", "embedding dimension 2");
  const Eigen::MatrixXd& e = s.embedding1;
  for (int p = 0; p < static_cast<int>(s.primitives.size()); ++p) {
    const PrimitiveEntry& m = s.primitives[p];
    if (m.box_min.empty()) continue;
    const double y_lo = m.box_min.size() > 1 ? m.box_min[1] : 0.0, y_hi = m.box_max.size() > 1 ? m.box_max[1] : 0.0;
    const auto [x_lo_px, y_lo_px] = view.place(m.box_min[0], y_lo);
    const auto [x_hi_px, y_hi_px] = view.place(m.box_max[0], y_hi);
    // A singleton's box has no extent: draw it as a small square so it stays visible.
    const double left = std::min(x_lo_px, x_hi_px - 6) - 3, right = std::max(x_hi_px, left + 12) + 3;
    const double top = std::min(y_hi_px, y_lo_px - 6) - 3, bottom = std::max(y_lo_px, top + 12) + 3;
    svg.rect(left, top, right - left, bottom - top, category_color(p), category_color(p), 1.2, 0.12,
             fmt::format("primitive {}: {} exemplars", p, m.exemplars.size()));
    svg.rect(left, top, right - left, bottom - top, "none", category_color(p), 1.2);
    svg.text(left, top - 3, fmt::format("P{}", p), 10, "start", category_color(p), "bold");
  }
  for (Eigen::Index i = 0; i < e.rows(); ++i) {
    const auto [px, py] = view.place(coordinate(e, i, 0), coordinate(e, i, 1));
    const std::string color = category_color(s.segments[i].primitive);
    const bool pinned = view.pinned(coordinate(e, i, 0), coordinate(e, i, 1));
    svg.circle(px, py, pinned ? 3.4 : 2.6, pinned ? "#ffffff" : color, pinned ? color : "none",
               segment_tooltip(s, static_cast<std::size_t>(i)));
  }
  pinned_note(svg, view, area);
  return svg.str();
}

std::string behavior_hierarchy_svg(const SessionReport& s) {
  const char* id = "behavior-hierarchy";
  const char* title = "Behaviors above their component primitives";
  if (s.primitives.empty()) return empty_plot(id, title, "no vocabulary (run derive)");
  const int P = static_cast<int>(s.primitives.size()), B = static_cast<int>(s.behaviors.size());
  // Primitives in order of their first embedding coordinate (neighbours in the embedding
  // stay neighbours here), evenly spaced; each behavior above the mean of its components.
  std::vector<double> centre(P, 0.0);
  for (int p = 0; p < P; ++p) {
    const PrimitiveEntry& m = s.primitives[p];
    if (!m.box_min.empty()) centre[p] = 0.5 * (m.box_min[0] + m.box_max[0]);
  }
  std::vector<int> order(P);
  for (int p = 0; p < P; ++p) order[p] = p;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return centre[a] < centre[b]; });
  const double left = 40.0, right = kWide - 40.0;
  std::vector<double> px(P);
  for (int r = 0; r < P; ++r) px[order[r]] = P == 1 ? kWide / 2 : left + (right - left) * r / (P - 1.0);
  std::vector<double> wanted(B, kWide / 2);
  for (int b = 0; b < B; ++b) {
    double sum = 0.0;
    for (const int c : s.behaviors[b].components) sum += px[c];
    if (!s.behaviors[b].components.empty()) wanted[b] = sum / static_cast<double>(s.behaviors[b].components.size());
  }
  std::vector<int> border(B);
  for (int b = 0; b < B; ++b) border[b] = b;
  std::stable_sort(border.begin(), border.end(), [&](int a, int b) { return wanted[a] < wanted[b]; });
  // Keep behavior boxes apart: at least `spacing` between neighbours, then centre the row.
  const double spacing = std::min(110.0, (right - left) / std::max(1, B));
  std::vector<double> bx(B);
  double previous = -1e9;
  for (const int b : border) {
    bx[b] = std::max(wanted[b], previous + spacing);
    previous = bx[b];
  }
  if (B > 0) {
    const double lo = bx[border.front()], hi = bx[border.back()];
    const double shift = hi - lo > right - left ? left - lo : std::clamp(0.0, left - lo, right - hi);
    const double squeeze = hi - lo > right - left ? (right - left) / (hi - lo) : 1.0;
    for (double& v : bx) v = squeeze == 1.0 ? v + shift : left + (v - lo) * squeeze;
  }
  const double top_y = 58.0, bottom_y = 240.0;
  Svg svg(kWide, 300, id, title);
  svg.text(12, 22, "behaviors", 12, "start", "#555", "bold");
  svg.text(12, bottom_y + 48, "primitives (first embedding, ordered by dimension 1)", 12, "start", "#555", "bold");
  for (int b = 0; b < B; ++b) {
    for (const int c : s.behaviors[b].components) {
      svg.path(fmt::format("M{},{} C{},{} {},{} {},{}", format_number(bx[b], 6), top_y + 14, format_number(bx[b], 6),
                           (top_y + bottom_y) / 2, format_number(px[c], 6), (top_y + bottom_y) / 2,
                           format_number(px[c], 6), bottom_y - 10),
               category_color(b), 1.6, {}, 0.75);
    }
  }
  for (int b = 0; b < B; ++b) {
    const std::string label = fmt::format("B{}", b);
    svg.rect(bx[b] - 26, top_y - 14, 52, 28, category_color(b), "#ffffff", 1.0, 1.0,
             fmt::format("behavior {}: {} segments, components {}", b, s.behaviors[b].segment_count,
                         fmt::join(s.behaviors[b].components, ", ")));
    svg.text(bx[b], top_y + 5, label, 13, "middle", "#ffffff", "bold");
  }
  for (int p = 0; p < P; ++p) {
    svg.circle(px[p], bottom_y, 10, category_color(p), "#ffffff",
               fmt::format("primitive {}: {} exemplars", p, s.primitives[p].exemplars.size()));
    svg.text(px[p], bottom_y + 26, fmt::format("P{}", p), 11, "middle", "#333");
  }
  return svg.str();
}

std::string hand_paths_svg(const SessionReport& s, int primitive) {
  const std::string id = fmt::format("hands-p{}", primitive);
  const std::string title = fmt::format("Primitive {}: hand trajectories of exemplars and samples", primitive);
  const PrimitiveEntry& m = s.primitives.at(primitive);
  if (m.exemplar_paths.empty() && m.sample_paths.empty())
    return empty_plot(id, title, "no hand joints found for this skeleton");
  // One scale for every primitive of the session, so panels compare.
  Extent x, y;
  for (const PrimitiveEntry& q : s.primitives) {
    for (const auto* paths : {&q.exemplar_paths, &q.sample_paths}) {
      for (const HandPaths& h : *paths) {
        for (const Path* path : {&h.left, &h.right}) {
          for (const auto& point : *path) {
            x.add(point[0]);
            y.add(point[1]);
          }
        }
      }
    }
  }
  const auto [x0, x1] = padded(x.lo, x.hi, 0.05);
  const auto [y0, y1] = padded(y.lo, y.hi, 0.05);
  const double panel = 210.0;
  const double units_per_px = std::max((x1 - x0) / panel, (y1 - y0) / panel);
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  Svg svg(2 * panel + 150, panel + 78, id, title);
  const std::string color = category_color(primitive);
  for (int side = 0; side < 2; ++side) {
    const PlotArea area{58.0 + side * (panel + 70.0), 24.0, panel, panel};
    const LinearScale sx{cx - 0.5 * units_per_px * panel, cx + 0.5 * units_per_px * panel, area.left, area.right()};
    const LinearScale sy{cy - 0.5 * units_per_px * panel, cy + 0.5 * units_per_px * panel, area.bottom(), area.top};
    svg.axes(area, sx, sy, "x (root frame)", "y (root frame)", 5, 5);
    const std::string& joint = side == 0 ? s.left_hand : s.right_hand;
    svg.text(area.left, 16, fmt::format("{} hand ({})", side == 0 ? "left" : "right", joint), 12, "start", "#333",
             "bold");
    auto draw = [&](const std::vector<HandPaths>& all, std::string_view stroke, double width, double opacity) {
      for (const HandPaths& h : all) {
        const Path& path = side == 0 ? h.left : h.right;
        std::vector<std::pair<double, double>> points;
        for (const auto& point : path) points.emplace_back(sx(point[0]), sy(point[1]));
        svg.polyline(points, stroke, width, opacity);
        if (!points.empty()) svg.circle(points.front().first, points.front().second, 2.2, stroke, "none", {}, opacity);
      }
    };
    // Samples over exemplars: they interpolate between them, so drawn below they would hide.
    draw(m.exemplar_paths, color, 2.2, 0.9);
    draw(m.sample_paths, "#4a4a55", 0.7, 0.45);
  }
  svg.legend(58, panel + 70,
             {{fmt::format("exemplars ({} drawn)", m.exemplar_paths.size()), color},
              {fmt::format("interpolated samples ({} drawn)", m.sample_paths.size()), "#4a4a55"}},
             2 * panel);
  return svg.str();
}

std::string transition_graph_svg(const SessionReport& s, int behavior) {
  const std::string id = fmt::format("transitions-b{}", behavior);
  const std::string title = fmt::format("Behavior {}: transitions between its primitives", behavior);
  const std::vector<int>& c = s.behaviors.at(behavior).components;
  const int n = static_cast<int>(c.size());
  const double width = 440, height = 400, cx = width / 2, cy = height / 2 + 6, radius = n == 1 ? 0.0 : 140.0,
               node = 19.0;
  Svg svg(width, height, id, title);
  svg.arrow_marker(id + "-arrow", "#555");
  svg.arrow_marker(id + "-arrow-invalid", "#c0392b");
  std::vector<double> nx(n), ny(n), angle(n);
  for (int i = 0; i < n; ++i) {
    angle[i] = -std::numbers::pi / 2 + 2 * std::numbers::pi * i / std::max(1, n);
    nx[i] = cx + radius * std::cos(angle[i]);
    ny[i] = cy + radius * std::sin(angle[i]);
  }
  const bool have_matrix = s.transitions.rows() == s.primitive_count && s.transitions.cols() == s.primitive_count;
  for (int i = 0; i < n && have_matrix; ++i) {
    for (int j = 0; j < n; ++j) {
      const double p = s.transitions(c[i], c[j]);
      if (!(p > 0.0)) continue;
      const bool valid = s.valid.rows() == s.primitive_count && s.valid(c[i], c[j]) != 0;
      const std::string stroke = valid ? "#555" : "#c0392b";
      const std::string marker = id + (valid ? "-arrow" : "-arrow-invalid");
      const double w = 1.0 + 4.0 * p;
      double lx, ly;
      if (i == j) {  // a loop outward from the node
        const double a = n == 1 ? -std::numbers::pi / 2 : angle[i];
        const double ax = nx[i] + node * std::cos(a - 0.45), ay = ny[i] + node * std::sin(a - 0.45);
        const double bx = nx[i] + node * std::cos(a + 0.45), by = ny[i] + node * std::sin(a + 0.45);
        const double far = 62.0;
        svg.path(
            fmt::format("M{},{} C{},{} {},{} {},{}", format_number(ax, 6), format_number(ay, 6),
                        format_number(nx[i] + far * std::cos(a - 0.7), 6),
                        format_number(ny[i] + far * std::sin(a - 0.7), 6),
                        format_number(nx[i] + far * std::cos(a + 0.7), 6),
                        format_number(ny[i] + far * std::sin(a + 0.7), 6), format_number(bx, 6), format_number(by, 6)),
            stroke, w, marker);
        lx = nx[i] + (far - 6) * std::cos(a);
        ly = ny[i] + (far - 6) * std::sin(a);
      } else {
        // Curved to the right of the direction of travel, so a->b and b->a stay apart.
        const double dx = nx[j] - nx[i], dy = ny[j] - ny[i], length = std::hypot(dx, dy);
        const double ux = dx / length, uy = dy / length;
        const double mx = 0.5 * (nx[i] + nx[j]) - uy * 26, my = 0.5 * (ny[i] + ny[j]) + ux * 26;
        auto towards = [&](double fx, double fy, double tx, double ty) {
          const double d = std::hypot(tx - fx, ty - fy);
          return std::pair<double, double>{fx + (tx - fx) * node / d, fy + (ty - fy) * node / d};
        };
        const auto [sx, sy] = towards(nx[i], ny[i], mx, my);
        const auto [ex, ey] = towards(nx[j], ny[j], mx, my);
        svg.path(fmt::format("M{},{} Q{},{} {},{}", format_number(sx, 6), format_number(sy, 6), format_number(mx, 6),
                             format_number(my, 6), format_number(ex, 6), format_number(ey, 6)),
                 stroke, w, marker);
        lx = 0.25 * sx + 0.5 * mx + 0.25 * ex;
        ly = 0.25 * sy + 0.5 * my + 0.25 * ey;
      }
      svg.rect(lx - 15, ly - 9, 30, 15, "#ffffff", "none", 0.0, 0.85);
      svg.text(lx, ly + 2.5, format_number(p, 2), 10.5, "middle", valid ? "#222" : "#c0392b");
    }
  }
  for (int i = 0; i < n; ++i) {
    svg.circle(nx[i], ny[i], node, category_color(c[i]), "#ffffff", fmt::format("primitive {}", c[i]));
    svg.text(nx[i], ny[i] + 4.5, fmt::format("P{}", c[i]), 12.5, "middle", "#ffffff", "bold");
  }
  svg.text(10, height - 10,
           "arrow width and label: P(next primitive | current); red: no sample pair within the hop threshold", 10,
           "start", "#666");
  return svg.str();
}

}  // namespace mv::io::report
