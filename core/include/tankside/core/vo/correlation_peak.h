#pragma once
// The peaks of a normalised cross-correlation surface (seed paper eq. 12) and how much they
// can be trusted: the highest, how sharply it stands out from its neighbours, and the next
// highest peaks outside its main lobe (competing matches on a periodic or self-similar floor).

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace tankside::core {

struct CorrelationPeak {
  cv::Point location{0, 0};  // integer position of the local maximum in the surface
  double score = 0.0;        // its value
  // Score minus the mean of the four neighbours: how pointed the peak is (0 for a plateau).
  double sharpness = 0.0;
  // Sub-pixel position of the maximum relative to `location` from a parabola through the
  // peak and its neighbours along each axis, each in [-0.5, 0.5] (0 on the surface's edge).
  Eigen::Vector2d subpixel_offset = Eigen::Vector2d::Zero();
};

struct CorrelationPeaks {
  // Highest first; each outside the main lobes of those before it. Never empty without a mask.
  std::vector<CorrelationPeak> peaks;

  const CorrelationPeak& best() const { return peaks.front(); }
  // Second peak / best peak, 0 when there is no second peak or it is not positive.
  double peakRatio() const;
};

// `surface` is CV_32F and not empty. A main lobe is the square of at least `lobe_radius_px`
// around its maximum, grown along the axes while the surface keeps falling away from the
// peak. Returns up to `max_peaks` peaks. With `allowed` (CV_8U of the surface's size, not
// empty) only positions where it is non-zero can be peaks (a gate from a known motion); the
// result is empty when it allows none.
CorrelationPeaks findCorrelationPeaks(const cv::Mat& surface, int lobe_radius_px, int max_peaks,
                                      const cv::Mat& allowed = cv::Mat());

}  // namespace tankside::core
