#include "tankside/core/sim/procedural_texture.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace tankside::core {
namespace {

struct Difference {
  double largest = 0.0;
  double share = 0.0;  // of texels that differ at all
};

Difference compare(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  double largest = 0.0;
  cv::minMaxLoc(diff, nullptr, &largest);
  return {largest, static_cast<double>(cv::countNonZero(diff)) / static_cast<double>(a.total())};
}

// The separable interpolation draws the surface the resize does, to one unit of the result,
// for cells small and large, on floors small enough for one resize and large enough for bands.
TEST(LatticeNoise, SeparableInterpolationMatchesTheResize) {
  const struct {
    cv::Size size;
    double cell;
  } cases[] = {{{640, 480}, 40}, {{900, 700}, 150}, {{4700, 4200}, 350}, {{4700, 4200}, 1000}, {{3001, 2999}, 7}};
  for (const auto& c : cases) {
    const cv::Mat resized = latticeNoise(c.size, c.cell, 1000.0, 17, LatticeInterpolation::kResize);
    const cv::Mat separable = latticeNoise(c.size, c.cell, 1000.0, 17, LatticeInterpolation::kSeparable);
    ASSERT_EQ(resized.size(), c.size);
    ASSERT_EQ(separable.size(), c.size);
    ASSERT_EQ(separable.type(), CV_16SC1);
    const Difference d = compare(resized, separable);
    EXPECT_LE(d.largest, 1.0) << c.size << " cell " << c.cell;
    EXPECT_LT(d.share, 1e-3) << c.size << " cell " << c.cell;
    // The field itself: not flat, and within the lattice's amplitude times the bicubic
    // kernel's overshoot (at most its absolute sum squared, about 1.6).
    cv::Scalar mean;
    cv::Scalar sigma;
    cv::meanStdDev(separable, mean, sigma);
    double low = 0.0;
    double high = 0.0;
    cv::minMaxLoc(separable, &low, &high);
    EXPECT_GT(sigma[0], 150.0) << c.cell;
    EXPECT_GT(low, -1600.0);
    EXPECT_LT(high, 1600.0);
  }
}

TEST(LatticeNoise, TheSameSeedGivesTheSameField) {
  const cv::Mat a = latticeNoise({800, 600}, 300, 500.0, 5);
  const cv::Mat b = latticeNoise({800, 600}, 300, 500.0, 5);
  const cv::Mat other = latticeNoise({800, 600}, 300, 500.0, 6);
  EXPECT_EQ(compare(a, b).largest, 0.0);
  EXPECT_GT(compare(a, other).largest, 100.0);
}

}  // namespace
}  // namespace tankside::core
