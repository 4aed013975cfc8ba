#include "io/report/selection_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/report/svg.hpp"

namespace mv::io::report {

namespace {

constexpr double kWidth = 960.0;
constexpr double kPanel = 250.0;  // plot width of each of the three panels
constexpr double kHeight = 240.0;

/// A panel of curves over `x` (log-scaled when `log_x`), the chosen x marked by a dashed line.
void panel(Svg& svg, const PlotArea& area, const std::vector<double>& x,
           const std::vector<std::pair<std::string, std::vector<double>>>& curves, double chosen, bool log_x,
           const std::string& x_label, const std::string& y_label, const std::vector<int>* clusters,
           bool unit_range = true) {
  if (x.empty()) {
    svg.text(area.left + area.width / 2, area.top + area.height / 2, "not measured", 12, "middle", "#777");
    return;
  }
  const auto fx = [&](double v) { return log_x ? std::log10(v) : v; };
  // Scores and correlations on [0, 1] (or wider); a residual variance on its own range.
  double lo = 0.0, hi = unit_range ? 1.0 : 0.0;
  for (const auto& [name, values] : curves) {
    for (const double v : values) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  const auto [x_lo, x_hi] = padded(fx(x.front()), fx(x.back()));
  const auto [y_lo, y_hi] = padded(lo, hi);
  const LinearScale sx{x_lo, x_hi, area.left, area.right()};
  const LinearScale sy{y_lo, y_hi, area.bottom(), area.top};
  svg.axes(area, sx, sy, x_label, y_label, 5, 5);
  svg.line(sx(fx(chosen)), area.top, sx(fx(chosen)), area.bottom(), "#444", 1.2, 1.0, "4 3");
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& [name, values] = curves[c];
    std::vector<std::pair<double, double>> points;
    for (std::size_t i = 0; i < values.size() && i < x.size(); ++i) {
      if (!std::isfinite(values[i])) continue;
      points.emplace_back(sx(fx(x[i])), sy(values[i]));
      const std::string tip = fmt::format("{} {} at {}{}", name, format_number(values[i]), format_number(x[i]),
                                          clusters ? fmt::format(": {} clusters", (*clusters)[i]) : "");
      svg.circle(points.back().first, points.back().second, 2.5, category_color(static_cast<int>(c)), "none", tip);
    }
    svg.polyline(points, category_color(static_cast<int>(c)), 1.5);
    svg.text(area.left + 6, area.top + 14 + 14 * static_cast<double>(c), name, 11, "start",
             category_color(static_cast<int>(c)));
  }
}

}  // namespace

std::string selection_svg(const SessionReport& s, bool behaviors) {
  const char* id = behaviors ? "selection-behaviors" : "selection-primitives";
  const std::string title =
      behaviors ? "Label-free choice of the behavior pass" : "Label-free choice of the primitive pass";
  if (!s.selection) {
    Svg svg(kWidth, 60, id, title);
    svg.text(kWidth / 2, 34, "derived without auto: the parameters were given", 13, "middle", "#777");
    return svg.str();
  }
  const PassEvidence& e = behaviors ? s.selection->behaviors : s.selection->primitives;
  Svg svg(kWidth, kHeight + 60, id, title);
  const auto area = [](int i) { return PlotArea{60.0 + i * (kPanel + 65.0), 24.0, kPanel, kHeight - 40.0}; };
  std::vector<double> k(e.k.begin(), e.k.end());
  panel(svg, area(0), k, {{"geodesic correlation with next k", e.geodesic_correlation}}, e.chosen_k, false, "k", "",
        nullptr);
  std::vector<double> dims;
  for (std::size_t d = 1; d <= e.residual_variance.size(); ++d) dims.push_back(static_cast<double>(d));
  panel(svg, area(1), dims, {{"residual variance", e.residual_variance}}, e.chosen_dims, false, "dimensions", "",
        nullptr, false);
  panel(svg, area(2), e.separations, e.scores, e.chosen_separation, true, "log10 relative separation", "", &e.clusters);
  svg.text(60, kHeight + 40,
           fmt::format("chosen: k = {}, {} dimensions, relative separation {} (dashed lines)", e.chosen_k,
                       e.chosen_dims, format_number(e.chosen_separation)),
           12, "start", "#333");
  return svg.str();
}

}  // namespace mv::io::report
