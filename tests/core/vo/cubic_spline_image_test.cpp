// The cubic B-spline image: interpolating, exact for cubics, and unbiased between pixels.
#include "tankside/core/vo/cubic_spline_image.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

cv::Mat fromFunction(int width, int height, double (*f)(double, double)) {
  cv::Mat image(height, width, CV_32FC1);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) image.at<float>(v, u) = static_cast<float>(f(u, v));
  }
  return image;
}

TEST(CubicSplineImage, PassesThroughEveryPixel) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> value(-100.0f, 100.0f);
  cv::Mat image(40, 50, CV_32FC1);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) image.at<float>(v, u) = value(rng);
  }
  cv::Mat c;
  cubicSplineCoefficients(image, c);
  for (int v = 1; v < image.rows - 2; ++v) {
    for (int u = 1; u < image.cols - 2; ++u) {
      float sampled = 0.0f;
      ASSERT_TRUE(sampleCubicSpline(c, static_cast<float>(u), static_cast<float>(v), sampled));
      EXPECT_NEAR(sampled, image.at<float>(v, u), 2e-3f) << u << "," << v;
    }
  }
}

TEST(CubicSplineImage, ReproducesACubicBetweenPixelsAwayFromTheBorders) {
  // Fourth-order accuracy: a cubic polynomial is reproduced exactly (the mirrored borders
  // disturb it within a few pixels of the edge only).
  const auto cubic = [](double u, double v) { return 0.001 * u * u * u - 0.02 * u * v + 0.3 * v * v - u + 5.0; };
  const cv::Mat image = fromFunction(80, 60, +cubic);
  cv::Mat c;
  cubicSplineCoefficients(image, c);
  for (double v = 20.0; v < 40.0; v += 0.37) {
    for (double u = 20.0; u < 60.0; u += 0.41) {
      float sampled = 0.0f;
      ASSERT_TRUE(sampleCubicSpline(c, static_cast<float>(u), static_cast<float>(v), sampled));
      EXPECT_NEAR(sampled, cubic(u, v), 2e-3 * std::max(1.0, std::abs(cubic(u, v)))) << u << "," << v;
    }
  }
}

TEST(CubicSplineImage, AWaveIsSampledWithoutABiasOddAboutTheHalfPixel) {
  // Linear interpolation of a 6-pixel wave errs by phi (1 - phi) (1 - 2 phi) f'''/6 besides
  // its even term; the spline's error at phi and 1 - phi must be the same (no odd term) and
  // small against the linear one.
  const double k = 2.0 * 3.14159265358979 / 6.0;
  const auto wave = [](double u, double) { return std::sin(2.0 * 3.14159265358979 / 6.0 * u); };
  const cv::Mat image = fromFunction(120, 8, +wave);
  cv::Mat c;
  cubicSplineCoefficients(image, c);
  for (double phi : {0.17, 0.3}) {
    for (int u0 = 40; u0 < 80; ++u0) {
      float a = 0.0f;
      float b = 0.0f;
      ASSERT_TRUE(sampleCubicSpline(c, static_cast<float>(u0 + phi), 4.0f, a));
      ASSERT_TRUE(sampleCubicSpline(c, static_cast<float>(u0 + 1 - phi), 4.0f, b));
      const double spline_error_a = a - std::sin(k * (u0 + phi));
      const double linear_error =
          (1 - phi) * std::sin(k * u0) + phi * std::sin(k * (u0 + 1)) - std::sin(k * (u0 + phi));
      EXPECT_LT(std::abs(spline_error_a), 0.1 * std::max(std::abs(linear_error), 0.05)) << u0 << " " << phi;
      EXPECT_LT(std::abs(b - std::sin(k * (u0 + 1 - phi))), 0.02) << u0 << " " << phi;
    }
  }
}

TEST(CubicSplineImage, RefusesSamplesWhoseTapsLeaveTheImage) {
  cv::Mat c;
  cubicSplineCoefficients(cv::Mat::ones(10, 10, CV_32FC1), c);
  float value = 0.0f;
  EXPECT_TRUE(sampleCubicSpline(c, 1.0f, 1.0f, value));
  EXPECT_NEAR(value, 1.0f, 1e-4f);
  EXPECT_FALSE(sampleCubicSpline(c, 0.9f, 5.0f, value));
  EXPECT_FALSE(sampleCubicSpline(c, 5.0f, 8.0f, value));
  EXPECT_FALSE(sampleCubicSpline(c, std::nanf(""), 5.0f, value));
}

}  // namespace
}  // namespace tankside::core
