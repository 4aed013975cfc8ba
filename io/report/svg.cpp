#include "io/report/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace mv::io::report {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string format_number(double value, int digits) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  if (value == 0.0) return "0";
  std::string s = fmt::format("{:.{}g}", value, digits);
  // "1.20e+03" style only for very large or small values; trim zeros of plain decimals.
  if (s.find('e') == std::string::npos && s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

std::string category_color(int index) {
  // Tableau 10 plus two, ordered so that neighbouring indices differ strongly.
  static constexpr std::array<const char*, 12> kColors = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759",
                                                          "#76b7b2", "#edc948", "#b07aa1", "#ff9da7",
                                                          "#9c755f", "#86bcb6", "#d37295", "#8cd17d"};
  if (index < 0) return "#bbbbbb";
  return kColors[static_cast<std::size_t>(index) % kColors.size()];
}

double LinearScale::operator()(double value) const {
  if (domain_hi == domain_lo) return 0.5 * (range_lo + range_hi);
  return range_lo + (value - domain_lo) / (domain_hi - domain_lo) * (range_hi - range_lo);
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1 || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double rough = (hi - lo) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(rough)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= rough) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::pair<double, double> padded(double lo, double hi, double fraction) {
  if (!(hi > lo)) return {lo - 0.5, lo + 0.5};
  const double pad = (hi - lo) * fraction;
  return {lo - pad, hi + pad};
}

Svg::Svg(double width, double height, std::string_view id, std::string_view title)
    : width_(width), height_(height), id_(id), title_(title) {}

namespace {
std::string tooltip_element(std::string_view tooltip) {
  return tooltip.empty() ? std::string() : "<title>" + xml_escape(tooltip) + "</title>";
}
std::string n(double v) { return format_number(v, 6); }
// "/>" or ">[<title>tooltip</title>]</name>" (appended piecewise: GCC 12 misreports
// literal + std::string concatenations under -Werror=restrict).
void close_element(std::string& body, std::string_view name, std::string_view tooltip) {
  if (tooltip.empty()) {
    body += "/>";
    return;
  }
  body += '>';
  body += tooltip_element(tooltip);
  body += "</";
  body += name;
  body += '>';
}
}  // namespace

void Svg::rect(double x, double y, double w, double h, std::string_view fill, std::string_view stroke,
               double stroke_width, double opacity, std::string_view tooltip) {
  body_ +=
      fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"{}\"",
                  n(x), n(y), n(std::max(w, 0.0)), n(std::max(h, 0.0)), fill, stroke, n(stroke_width));
  if (opacity != 1.0) body_ += fmt::format(" opacity=\"{}\"", n(opacity));
  close_element(body_, "rect", tooltip);
}

void Svg::line(double x1, double y1, double x2, double y2, std::string_view stroke, double width, double opacity,
               std::string_view dash) {
  body_ += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"", n(x1), n(y1),
                       n(x2), n(y2), stroke, n(width));
  if (opacity != 1.0) body_ += fmt::format(" stroke-opacity=\"{}\"", n(opacity));
  if (!dash.empty()) body_ += fmt::format(" stroke-dasharray=\"{}\"", dash);
  body_ += "/>";
}

void Svg::circle(double cx, double cy, double r, std::string_view fill, std::string_view stroke,
                 std::string_view tooltip, double opacity) {
  body_ +=
      fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"{}\"", n(cx), n(cy), n(r), fill, stroke);
  if (opacity != 1.0) body_ += fmt::format(" fill-opacity=\"{}\"", n(opacity));
  close_element(body_, "circle", tooltip);
}

void Svg::polyline(const std::vector<std::pair<double, double>>& points, std::string_view stroke, double width,
                   double opacity) {
  if (points.size() < 2) return;
  std::string coordinates;
  for (const auto& [x, y] : points) coordinates += format_number(x, 5) + "," + format_number(y, 5) + " ";
  coordinates.pop_back();
  body_ +=
      fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"",
                  coordinates, stroke, n(width));
  if (opacity != 1.0) body_ += fmt::format(" stroke-opacity=\"{}\"", n(opacity));
  body_ += "/>";
}

void Svg::path(std::string_view d, std::string_view stroke, double width, std::string_view marker_end, double opacity) {
  body_ += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"", d, stroke, n(width));
  if (!marker_end.empty()) body_ += fmt::format(" marker-end=\"url(#{})\"", marker_end);
  if (opacity != 1.0) body_ += fmt::format(" stroke-opacity=\"{}\"", n(opacity));
  body_ += "/>";
}

void Svg::text(double x, double y, std::string_view text, double size, std::string_view anchor, std::string_view fill,
               std::string_view weight, double rotate_deg) {
  body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{}\" fill=\"{}\"", n(x), n(y), n(size),
                       anchor, fill);
  if (weight != "normal") body_ += fmt::format(" font-weight=\"{}\"", weight);
  if (rotate_deg != 0.0) body_ += fmt::format(" transform=\"rotate({} {} {})\"", n(rotate_deg), n(x), n(y));
  body_ += '>';
  body_ += xml_escape(text);
  body_ += "</text>";
}

void Svg::arrow_marker(std::string_view id, std::string_view color) {
  defs_ += fmt::format(
      "<marker id=\"{}\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
      "orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"{}\"/></marker>",
      id, color);
}

void Svg::axes(const PlotArea& area, const LinearScale& x, const LinearScale& y, std::string_view x_label,
               std::string_view y_label, int x_ticks, int y_ticks) {
  rect(area.left, area.top, area.width, area.height, "#fbfbfd", "#c8c8d0");
  for (const double t : nice_ticks(std::min(x.domain_lo, x.domain_hi), std::max(x.domain_lo, x.domain_hi), x_ticks)) {
    const double px = x(t);
    line(px, area.top, px, area.bottom(), "#e6e6ec", 1.0);
    line(px, area.bottom(), px, area.bottom() + 4, "#888", 1.0);
    text(px, area.bottom() + 16, format_number(t), 11, "middle", "#555");
  }
  for (const double t : nice_ticks(std::min(y.domain_lo, y.domain_hi), std::max(y.domain_lo, y.domain_hi), y_ticks)) {
    const double py = y(t);
    line(area.left, py, area.right(), py, "#e6e6ec", 1.0);
    line(area.left - 4, py, area.left, py, "#888", 1.0);
    text(area.left - 7, py + 4, format_number(t), 11, "end", "#555");
  }
  if (!x_label.empty()) text(area.left + area.width / 2, area.bottom() + 34, x_label, 12, "middle", "#333");
  if (!y_label.empty()) text(area.left - 40, area.top + area.height / 2, y_label, 12, "middle", "#333", "normal", -90);
}

void Svg::legend(double x, double y, const std::vector<std::pair<std::string, std::string>>& label_colors,
                 double max_width) {
  double at = x, row = y;
  for (const auto& [label, color] : label_colors) {
    const double w = 22 + 7.0 * static_cast<double>(label.size());
    if (at + w > x + max_width && at > x) {
      at = x;
      row += 17;
    }
    rect(at, row - 9, 11, 11, color);
    text(at + 15, row, label, 11, "start", "#333");
    at += w;
  }
}

std::string Svg::str() const {
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" class=\"plot\" viewBox=\"0 0 {} {}\" width=\"{}\" "
      "height=\"{}\" "
      "role=\"img\" aria-label=\"{}\" font-family=\"Helvetica, Arial, sans-serif\">",
      xml_escape(id_), n(width_), n(height_), n(width_), n(height_), xml_escape(title_));
  out += "<title>" + xml_escape(title_) + "</title>";
  if (!defs_.empty()) out += "<defs>" + defs_ + "</defs>";
  out += body_;
  out += "</svg>\n";
  return out;
}

}  // namespace mv::io::report
