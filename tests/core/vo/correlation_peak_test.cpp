#include "tankside/core/vo/correlation_peak.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace tankside::core {
namespace {

// Two round peaks on a faintly rippled floor (where main lobes end): 0.9 at (10, 8) and 0.7
// at (30, 20).
cv::Mat twoPeaks() {
  cv::Mat surface(32, 48, CV_32F);
  for (int y = 0; y < surface.rows; ++y) {
    for (int x = 0; x < surface.cols; ++x) {
      const double a = 0.9 * std::exp(-((x - 10) * (x - 10) + (y - 8) * (y - 8)) / 4.0);
      const double b = 0.7 * std::exp(-((x - 30) * (x - 30) + (y - 20) * (y - 20)) / 4.0);
      const double floor = 0.02 * std::cos(1.3 * x) * std::cos(1.7 * y);
      surface.at<float>(y, x) = static_cast<float>(std::max({a, b, floor}));
    }
  }
  return surface;
}

TEST(CorrelationPeaks, TheHighestPeakComesFirstAndTheOtherIsItsRival) {
  const CorrelationPeaks peaks = findCorrelationPeaks(twoPeaks(), 2, 3);
  ASSERT_GE(peaks.peaks.size(), 2u);
  EXPECT_EQ(peaks.best().location, cv::Point(10, 8));
  EXPECT_EQ(peaks.peaks[1].location, cv::Point(30, 20));
  EXPECT_NEAR(peaks.peakRatio(), 0.7 / 0.9, 1e-6);
}

TEST(CorrelationPeaks, OnlyWhatTheMaskAllowsCanBeAPeak) {
  const cv::Mat surface = twoPeaks();
  cv::Mat allowed = cv::Mat::zeros(surface.size(), CV_8U);
  allowed(cv::Rect(24, 14, 13, 13)).setTo(1);  // around the lower peak only
  const CorrelationPeaks peaks = findCorrelationPeaks(surface, 2, 3, allowed);
  ASSERT_FALSE(peaks.peaks.empty());
  EXPECT_EQ(peaks.best().location, cv::Point(30, 20));
  EXPECT_NEAR(peaks.best().score, 0.7, 1e-6);
  // The higher peak outside the mask is no rival: what is left inside is the rippled floor.
  EXPECT_LT(peaks.peakRatio(), 0.05);
  for (const CorrelationPeak& peak : peaks.peaks) EXPECT_TRUE(allowed.at<std::uint8_t>(peak.location) != 0);
}

TEST(CorrelationPeaks, AMaskThatAllowsNothingGivesNoPeak) {
  const cv::Mat surface = twoPeaks();
  EXPECT_TRUE(findCorrelationPeaks(surface, 2, 3, cv::Mat::zeros(surface.size(), CV_8U)).peaks.empty());
}

}  // namespace
}  // namespace tankside::core
