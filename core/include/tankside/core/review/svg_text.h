#pragma once
// Small pieces shared by the SVG and HTML writers of the mission report.

#include <string>
#include <string_view>

namespace tankside::core {

// Text safe inside an XML/HTML element or a double-quoted attribute.
std::string escapeMarkup(std::string_view text);

// A number as SVG and CSS read it: at most `digits` significant digits, no exponent for
// ordinary magnitudes, "0" for zero, never "nan" (non-finite numbers become "0").
std::string svgNumber(double value, int digits = 6);

// A round tick spacing (1, 2 or 5 times a power of ten) giving about `ticks` steps over `span`.
double niceStep(double span, int ticks);

// A colour from a fixed palette, by index (wraps around), as "#rrggbb".
std::string paletteColour(std::size_t index);

// The colour of a track or of a filter's series ("truth", "deadreckon", "ekf", "fastslam", a
// compared run "A:..." or "B:...", the run before a re-run "earlier:..."), the same on the
// report's map, its plots and the station's; "#555555" for others.
std::string trackColour(const std::string& label);

}  // namespace tankside::core
