#include "tankside/core/review/svg_text.h"

#include <array>
#include <cmath>
#include <cstdio>

namespace tankside::core {

std::string escapeMarkup(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string svgNumber(double value, int digits) {
  if (!std::isfinite(value) || value == 0.0) return "0";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

double niceStep(double span, int ticks) {
  if (!(span > 0.0) || !std::isfinite(span) || ticks < 1) return 1.0;
  const double raw = span / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0;
  return nice * power;
}

std::string paletteColour(std::size_t index) {
  // Distinct on white and for the common colour-vision deficiencies (Okabe-Ito order).
  static constexpr std::array<const char*, 8> kPalette = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                                          "#e69f00", "#56b4e9", "#000000", "#f0e442"};
  return kPalette[index % kPalette.size()];
}

std::string trackColour(const std::string& label) {
  if (label == "truth") return "#2a9d3a";
  if (label == "deadreckon") return "#999999";
  if (label == "ekf") return "#c000c0";
  if (label == "fastslam") return "#0072b2";
  // The runs of a comparison (log_comparison.h) and the run before a re-run, whatever filter.
  if (label.starts_with("A:")) return "#e69f00";
  if (label.starts_with("B:")) return "#009e9e";
  if (label.starts_with("earlier:")) return "#8c564b";
  return "#555555";
}

}  // namespace tankside::core
