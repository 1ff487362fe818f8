#include "tankside/core/review/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "tankside/core/review/svg_text.h"

namespace tankside::core {

namespace {

constexpr double kLeft = 64.0;
constexpr double kRight = 150.0;  // room for the legend
constexpr double kTop = 28.0;
constexpr double kBottom = 40.0;

// The filter a series belongs to ("ekf 2-sigma" -> "ekf"), so a bound shares its colour.
std::string seriesOwner(const TimeSeries& s) {
  if (!s.bound) return s.label;
  const auto space = s.label.find(' ');
  return space == std::string::npos ? s.label : s.label.substr(0, space);
}

}  // namespace

std::string svgPlot(const Plot& plot, const SvgPlotOptions& options) {
  const double w = options.width_px;
  const double h = options.height_px;
  const double plot_w = std::max(10.0, w - kLeft - kRight);
  const double plot_h = std::max(10.0, h - kTop - kBottom);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" data-plot=\"" << escapeMarkup(plot.key)
      << "\" width=\"" << options.width_px << "\" height=\"" << options.height_px << "\" viewBox=\"0 0 "
      << options.width_px << ' ' << options.height_px << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  svg << "<text x=\"" << kLeft << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">" << escapeMarkup(plot.title)
      << "</text>\n";
  svg << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << svgNumber(plot_w) << "\" height=\""
      << svgNumber(plot_h) << "\" fill=\"none\" stroke=\"#888\"/>\n";

  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  double y0 = t0;
  double y1 = -t0;
  for (const TimeSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      if (!std::isfinite(s.value[i])) continue;
      t0 = std::min(t0, s.t_s[i]);
      t1 = std::max(t1, s.t_s[i]);
      y0 = std::min(y0, s.value[i]);
      y1 = std::max(y1, s.value[i]);
    }
  }
  if (!(t1 >= t0)) {
    const std::string reason = plot.empty_reason.empty() ? "no data" : plot.empty_reason;
    svg << "<text class=\"empty\" x=\"" << svgNumber(kLeft + 10) << "\" y=\"" << svgNumber(kTop + plot_h / 2)
        << "\" fill=\"#a00\">" << escapeMarkup(reason) << "</text>\n</svg>\n";
    return svg.str();
  }
  if (y0 > 0.0 && y0 < 0.3 * y1) y0 = 0.0;  // errors and ranges read best from zero
  if (t1 == t0) t1 = t0 + 1.0;
  if (y1 == y0) y1 = y0 + 1.0;
  const double pad = 0.05 * (y1 - y0);
  y1 += pad;
  if (y0 != 0.0) y0 -= pad;
  const auto px = [&](double t) { return kLeft + (t - t0) / (t1 - t0) * plot_w; };
  const auto py = [&](double v) { return kTop + plot_h - (v - y0) / (y1 - y0) * plot_h; };

  // Axes: round ticks inside the span.
  const double t_step = niceStep(t1 - t0, 8);
  for (double t = std::ceil(t0 / t_step) * t_step; t <= t1 + 1e-9 * t_step; t += t_step) {
    svg << "<line x1=\"" << svgNumber(px(t)) << "\" y1=\"" << svgNumber(kTop) << "\" x2=\"" << svgNumber(px(t))
        << "\" y2=\"" << svgNumber(kTop + plot_h) << "\" stroke=\"#eee\"/>"
        << "<text x=\"" << svgNumber(px(t)) << "\" y=\"" << svgNumber(kTop + plot_h + 14)
        << "\" text-anchor=\"middle\">" << svgNumber(t, 4) << "</text>\n";
  }
  const double y_step = niceStep(y1 - y0, 5);
  for (double v = std::ceil(y0 / y_step) * y_step; v <= y1 + 1e-9 * y_step; v += y_step) {
    svg << "<line x1=\"" << svgNumber(kLeft) << "\" y1=\"" << svgNumber(py(v)) << "\" x2=\""
        << svgNumber(kLeft + plot_w) << "\" y2=\"" << svgNumber(py(v)) << "\" stroke=\"#eee\"/>"
        << "<text x=\"" << svgNumber(kLeft - 4) << "\" y=\"" << svgNumber(py(v) + 4)
        << "\" text-anchor=\"end\">" << svgNumber(std::abs(v) < 1e-12 * y_step ? 0.0 : v, 4) << "</text>\n";
  }
  svg << "<text x=\"" << svgNumber(kLeft + plot_w / 2) << "\" y=\"" << svgNumber(h - 6)
      << "\" text-anchor=\"middle\">time (s)</text>\n";
  svg << "<text transform=\"translate(14," << svgNumber(kTop + plot_h / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << escapeMarkup(plot.y_label) << "</text>\n";

  std::map<std::string, std::string> colours;
  int legend_row = 0;
  for (const TimeSeries& s : plot.series) {
    const std::string owner = seriesOwner(s);
    if (!colours.contains(owner)) {
      const std::string known = trackColour(owner);
      colours[owner] = known != "#555555" ? known : paletteColour(colours.size());
    }
    const std::string& colour = colours[owner];
    svg << "<polyline data-series=\"" << escapeMarkup(s.label) << "\" fill=\"none\" stroke=\"" << colour
        << "\" stroke-width=\"" << (s.bound ? "1" : "1.5") << "\"" << (s.bound ? " stroke-dasharray=\"5,3\"" : "")
        << " points=\"";
    for (std::size_t i = 0; i < s.t_s.size(); ++i) {
      if (!std::isfinite(s.value[i])) continue;
      svg << svgNumber(px(s.t_s[i])) << ',' << svgNumber(py(s.value[i])) << ' ';
    }
    svg << "\"/>\n";
    const double ly = kTop + 6 + 14 * legend_row++;
    const double lx = kLeft + plot_w + 10;
    svg << "<line x1=\"" << svgNumber(lx) << "\" y1=\"" << svgNumber(ly) << "\" x2=\"" << svgNumber(lx + 18)
        << "\" y2=\"" << svgNumber(ly) << "\" stroke=\"" << colour << "\""
        << (s.bound ? " stroke-dasharray=\"5,3\"" : "") << "/><text x=\"" << svgNumber(lx + 22) << "\" y=\""
        << svgNumber(ly + 4) << "\">" << escapeMarkup(s.label) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace tankside::core
