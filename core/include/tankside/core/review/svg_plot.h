#pragma once
// A Plot (review_series.h) as an inline SVG line chart for the mission report: time on x,
// the plot's quantity on y, one polyline per series (bounds dashed, in the colour of the
// series they belong to), axes with round ticks and a legend. Each polyline carries
// data-series="LABEL" and its points in chart pixels. A plot without data is drawn as a
// frame with its empty_reason.

#include <string>

#include "tankside/core/review/review_series.h"

namespace tankside::core {

struct SvgPlotOptions {
  int width_px = 720;
  int height_px = 260;
};

std::string svgPlot(const Plot& plot, const SvgPlotOptions& options = {});

}  // namespace tankside::core
