#include "tankside/core/vo/correlation_peak.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

namespace tankside::core {

namespace {

// Vertex of the parabola through (-1, a), (0, b), (1, c), clamped to half a pixel.
double parabolaVertex(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

// Half-width of a peak's main lobe: from lobe_radius_px outwards as long as the surface keeps
// decreasing along each axis, so a broad peak's flanks are not taken for a second peak.
int lobeHalfWidth(const cv::Mat& surface, cv::Point peak, int lobe_radius_px) {
  int radius = lobe_radius_px;
  const cv::Point directions[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const cv::Point& d : directions) {
    int r = 1;
    float previous = surface.at<float>(peak);
    for (;; ++r) {
      const cv::Point p = peak + d * r;
      if (p.x < 0 || p.y < 0 || p.x >= surface.cols || p.y >= surface.rows) break;
      const float value = surface.at<float>(p);
      if (value >= previous) break;
      previous = value;
    }
    radius = std::max(radius, r - 1);
  }
  return radius;
}

CorrelationPeak describePeak(const cv::Mat& surface, cv::Point p) {
  CorrelationPeak peak;
  peak.location = p;
  const auto at = [&](int x, int y) { return static_cast<double>(surface.at<float>(y, x)); };
  peak.score = at(p.x, p.y);
  double neighbours = 0.0;
  int count = 0;
  if (p.x > 0 && p.x + 1 < surface.cols) {
    peak.subpixel_offset.x() = parabolaVertex(at(p.x - 1, p.y), at(p.x, p.y), at(p.x + 1, p.y));
    neighbours += at(p.x - 1, p.y) + at(p.x + 1, p.y);
    count += 2;
  }
  if (p.y > 0 && p.y + 1 < surface.rows) {
    peak.subpixel_offset.y() = parabolaVertex(at(p.x, p.y - 1), at(p.x, p.y), at(p.x, p.y + 1));
    neighbours += at(p.x, p.y - 1) + at(p.x, p.y + 1);
    count += 2;
  }
  peak.sharpness = count > 0 ? peak.score - neighbours / count : 0.0;
  return peak;
}

}  // namespace

double CorrelationPeaks::peakRatio() const {
  if (peaks.size() < 2 || peaks[1].score <= 0.0 || peaks[0].score <= 0.0) return 0.0;
  return peaks[1].score / peaks[0].score;
}

CorrelationPeaks findCorrelationPeaks(const cv::Mat& surface, int lobe_radius_px, int max_peaks,
                                      const cv::Mat& allowed) {
  CV_Assert(surface.type() == CV_32FC1 && !surface.empty() && max_peaks >= 1);
  CV_Assert(allowed.empty() || (allowed.type() == CV_8UC1 && allowed.size() == surface.size()));
  CorrelationPeaks result;
  cv::Mat remaining = surface.clone();
  constexpr float kTaken = -std::numeric_limits<float>::infinity();
  if (!allowed.empty()) remaining.setTo(kTaken, allowed == 0);
  while (static_cast<int>(result.peaks.size()) < max_peaks) {
    double value = 0.0;
    cv::Point location;
    cv::minMaxLoc(remaining, nullptr, &value, nullptr, &location);
    if (value == kTaken) break;
    result.peaks.push_back(describePeak(surface, location));
    const int lobe = lobeHalfWidth(surface, location, lobe_radius_px);
    const cv::Rect box =
        cv::Rect(location.x - lobe, location.y - lobe, 2 * lobe + 1, 2 * lobe + 1) &
        cv::Rect(0, 0, surface.cols, surface.rows);
    remaining(box).setTo(kTaken);
  }
  return result;
}

}  // namespace tankside::core
