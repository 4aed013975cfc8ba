#pragma once
// A small SVG writer for the report's plots: shapes, text (escaped), linear scales with
// round ticks, labelled axes and a categorical palette. Output is plain SVG 1.1 text that
// browsers render inline in HTML and that opens on its own in any viewer.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mv::io::report {

/// XML text escaping (&, <, >, ", ').
std::string xml_escape(std::string_view text);

/// Shortest readable form of a plot number: up to `digits` significant digits, no
/// trailing zeros ("0.25", "1200", "-3.1e-05").
std::string format_number(double value, int digits = 3);

/// Colour of category `index` (primitives, behaviors): 12 well-separated hues, repeating.
std::string category_color(int index);

/// Maps [domain_lo, domain_hi] onto [range_lo, range_hi] (a zero-width domain maps to the
/// middle of the range).
struct LinearScale {
  double domain_lo = 0.0, domain_hi = 1.0;
  double range_lo = 0.0, range_hi = 1.0;
  double operator()(double value) const;
};

/// About `count` round tick values (1, 2, 5 × 10^k steps) covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int count);

/// [lo, hi] widened by `fraction` of its width on each side (and to a unit width when empty).
std::pair<double, double> padded(double lo, double hi, double fraction = 0.05);

/// The rectangle of a plot inside its SVG, in pixels.
struct PlotArea {
  double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

class Svg {
 public:
  /// `id` becomes the root element's id (the browser test finds plots by it); `title` its
  /// accessible name.
  Svg(double width, double height, std::string_view id, std::string_view title);

  void rect(double x, double y, double w, double h, std::string_view fill, std::string_view stroke = "none",
            double stroke_width = 1.0, double opacity = 1.0, std::string_view tooltip = {});
  void line(double x1, double y1, double x2, double y2, std::string_view stroke, double width = 1.0,
            double opacity = 1.0, std::string_view dash = {});
  void circle(double cx, double cy, double r, std::string_view fill, std::string_view stroke = "none",
              std::string_view tooltip = {}, double opacity = 1.0);
  void polyline(const std::vector<std::pair<double, double>>& points, std::string_view stroke, double width = 1.0,
                double opacity = 1.0);
  /// An SVG path; `marker_end` names a marker defined with arrow_marker().
  void path(std::string_view d, std::string_view stroke, double width, std::string_view marker_end = {},
            double opacity = 1.0);
  /// `anchor`: start, middle or end.
  void text(double x, double y, std::string_view text, double size = 12.0, std::string_view anchor = "start",
            std::string_view fill = "#222", std::string_view weight = "normal", double rotate_deg = 0.0);
  /// Defines an arrowhead marker `id` in `color`.
  void arrow_marker(std::string_view id, std::string_view color);
  /// Frame, ticks, grid lines and axis labels of a plot.
  void axes(const PlotArea& area, const LinearScale& x, const LinearScale& y, std::string_view x_label,
            std::string_view y_label, int x_ticks = 6, int y_ticks = 5);
  /// A horizontal legend of coloured squares from (x, y).
  void legend(double x, double y, const std::vector<std::pair<std::string, std::string>>& label_colors,
              double max_width);

  std::string str() const;

 private:
  double width_, height_;
  std::string id_, title_;
  std::string defs_;
  std::string body_;
};

}  // namespace mv::io::report
