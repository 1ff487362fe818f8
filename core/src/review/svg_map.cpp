#include "tankside/core/review/svg_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "tankside/core/review/svg_text.h"

namespace tankside::core {

namespace {

struct Bounds {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  void add(const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return !(hi.x() >= lo.x()); }
};

}  // namespace

std::string svgMap(const MapDrawing& map, const SvgMapOptions& options) {
  Bounds bounds;
  for (const auto& polygon : map.outline_m) for (const auto& p : polygon) bounds.add(p);
  for (const auto& track : map.tracks) for (const auto& p : track.points_m) bounds.add(p);
  for (const auto& l : map.landmarks) bounds.add(l.position_m);
  for (const auto& p : map.true_landmarks_m) bounds.add(p);
  if (bounds.empty()) {
    bounds.add(Eigen::Vector2d(-1.0, -1.0));
    bounds.add(Eigen::Vector2d(1.0, 1.0));
  }
  const double margin = 0.05 * std::max({bounds.hi.x() - bounds.lo.x(), bounds.hi.y() - bounds.lo.y(), 0.5});
  const Eigen::Vector2d lo = bounds.lo.array() - margin;
  const Eigen::Vector2d hi = bounds.hi.array() + margin;
  const Eigen::Vector2d span = hi - lo;

  // Metres per screen pixel: strokes are given in world units (vector-effect is not read by
  // every renderer), so a 1.5 px line is 1.5 * px_m wide.
  const double px_m = std::max(span.x() / options.width_px, span.y() / options.height_px);
  const auto width = [&](double pixels) { return svgNumber(pixels * px_m); };
  std::ostringstream svg;
  // viewBox in world metres with y flipped: the box spans y in [-hi.y, -lo.y].
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"map\" width=\"" << options.width_px << "\" height=\""
      << options.height_px << "\" viewBox=\"" << svgNumber(lo.x(), 7) << ' ' << svgNumber(-hi.y(), 7) << ' '
      << svgNumber(span.x(), 7) << ' ' << svgNumber(span.y(), 7)
      << "\" preserveAspectRatio=\"xMidYMid meet\" font-family=\"sans-serif\">\n";
  svg << "<g transform=\"scale(1,-1)\" fill=\"none\" stroke-linejoin=\"round\">\n";

  const double step = niceStep(std::max(span.x(), span.y()), 10);
  svg << "<g class=\"grid\" stroke=\"#e4e4e4\" stroke-width=\"" << width(1) << "\">";
  for (double x = std::ceil(lo.x() / step) * step; x <= hi.x(); x += step) {
    svg << "<line x1=\"" << svgNumber(x) << "\" y1=\"" << svgNumber(lo.y()) << "\" x2=\"" << svgNumber(x)
        << "\" y2=\"" << svgNumber(hi.y()) << "\"/>";
  }
  for (double y = std::ceil(lo.y() / step) * step; y <= hi.y(); y += step) {
    svg << "<line x1=\"" << svgNumber(lo.x()) << "\" y1=\"" << svgNumber(y) << "\" x2=\"" << svgNumber(hi.x())
        << "\" y2=\"" << svgNumber(y) << "\"/>";
  }
  svg << "</g>\n";

  for (const auto& polygon : map.outline_m) {
    svg << "<polygon class=\"outline\" stroke=\"#333\" stroke-width=\"" << width(2) << "\" points=\"";
    for (const auto& p : polygon) svg << svgNumber(p.x(), 7) << ',' << svgNumber(p.y(), 7) << ' ';
    svg << "\"/>\n";
  }
  for (const auto& track : map.tracks) {
    svg << "<polyline data-track=\"" << escapeMarkup(track.label) << "\" stroke=\"" << escapeMarkup(track.colour)
        << "\" stroke-width=\"" << width(1.5) << "\" points=\"";
    for (const auto& p : track.points_m) svg << svgNumber(p.x(), 7) << ',' << svgNumber(p.y(), 7) << ' ';
    svg << "\"/>\n";
  }
  const double mark = 0.012 * std::max(span.x(), span.y());
  for (const auto& p : map.true_landmarks_m) {
    svg << "<rect class=\"true-landmark\" x=\"" << svgNumber(p.x() - mark) << "\" y=\"" << svgNumber(p.y() - mark)
        << "\" width=\"" << svgNumber(2 * mark) << "\" height=\"" << svgNumber(2 * mark)
        << "\" stroke=\"#555\" stroke-width=\"" << width(1) << "\"/>\n";
  }
  for (const auto& l : map.landmarks) {
    // 2-sigma ellipse: semi-axes 2 sqrt(eigenvalue) along the eigenvectors.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(l.covariance_m2);
    const Eigen::Vector2d values = eigen.eigenvalues().cwiseMax(0.0);
    const Eigen::Vector2d major = eigen.eigenvectors().col(1);
    const double angle_deg = std::atan2(major.y(), major.x()) * 180.0 / std::numbers::pi;
    const char* colour = l.permanent ? "#b000b0" : "#d8a0d8";
    svg << "<g class=\"landmark\" data-id=\"" << l.id << "\"><circle cx=\"" << svgNumber(l.position_m.x(), 7)
        << "\" cy=\"" << svgNumber(l.position_m.y(), 7) << "\" r=\"" << svgNumber(mark) << "\" fill=\"" << colour
        << "\"/><ellipse transform=\"translate(" << svgNumber(l.position_m.x(), 7) << ','
        << svgNumber(l.position_m.y(), 7) << ") rotate(" << svgNumber(angle_deg) << ")\" rx=\""
        << svgNumber(2.0 * std::sqrt(values(1))) << "\" ry=\"" << svgNumber(2.0 * std::sqrt(values(0)))
        << "\" stroke=\"" << colour << "\" stroke-width=\"" << width(1) << "\"/></g>\n";
  }
  svg << "</g>\n";
  svg << "<text x=\"" << svgNumber(lo.x() + 0.5 * margin) << "\" y=\"" << svgNumber(-hi.y() + 1.2 * margin)
      << "\" font-size=\"" << svgNumber(0.6 * margin) << "\" fill=\"#666\">grid " << svgNumber(step, 3)
      << " m</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace tankside::core
