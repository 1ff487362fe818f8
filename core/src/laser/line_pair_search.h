#pragma once
// Finding the two laser lines in one column profile of the refined method: candidate ridges,
// their colour, the pair the lasers' geometry admits, a missing partner where the geometry
// predicts it, and sub-pixel centres. Internal to the rangefinder (laser_rangefinder.cpp).

#include <algorithm>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "tankside/core/laser/laser_options.h"
#include "tankside/core/laser/laser_rangefinder.h"
#include "tankside/core/laser/undistorted_column_sampler.h"

namespace tankside::core::laser_detail {

inline constexpr int kSideWindowPx = 3;  // rows averaged for the background on each side

// The median of `values`, reordering them.
template <typename T>
double medianInPlace(std::vector<T>& values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(values.begin(), values.begin() + static_cast<long>(mid)));
  }
  return m;
}

// The lasers' geometry as the pairing step needs it, in undistorted rows.
struct PairGeometry {
  double cy_px = 0.0;
  double sep_min_px = 0.0;
  double sep_max_px = 0.0;
  double midline_slope = 0.0;  // expected midpoint = cy - slope * separation
  double tolerance_px = 0.0;
  double tolerance_fraction = 0.0;
};

struct PairChoice {
  bool found = false;
  bool ambiguous = false;
  double top_row = 0.0;     // profile indices of the two lines
  double bottom_row = 0.0;
  std::size_t ridge_a = 0;  // the pair's two ridges in the list searched
  std::size_t ridge_b = 0;
  double separation_px = 0.0;
  double midpoint_px = 0.0;
  double separation_sigma_px = 0.0;  // from the two centres' noise
};

// One profile to search: green values over rows [first, last) (indices from the sampler's
// first row), and the sampler profiles whose colour stands for it.
struct LineProfile {
  const float* green = nullptr;
  int first = 0;
  int last = 0;
  int colour_first = 0;
  int colour_count = 1;
};

// The pair of lines in `profile`, if the lasers' geometry admits one; any_ridge says whether
// any line-like ridge was seen at all.
PairChoice findLinePair(const LineProfile& profile, const cv::Mat& frame, const UndistortedColumnSampler& sampler,
                        const LaserRangefinderOptions& options, LaserRidgeScratch& scratch, double min_contrast_dn,
                        const PairGeometry& geometry, bool* any_ridge);

}  // namespace tankside::core::laser_detail
