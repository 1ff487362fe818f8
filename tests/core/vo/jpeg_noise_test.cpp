#include "tankside/core/vo/jpeg_noise.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "vo_pairs.h"

namespace tankside::core {
namespace {

cv::Mat grain(std::uint64_t seed) { return test::grainTexture({640, 480}, 1.5, seed); }

cv::Mat throughJpeg(const cv::Mat& grey, int quality) {
  std::vector<uchar> bytes;
  cv::imencode(".jpg", grey, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
}

TEST(JpegNoise, AFrameThatNeverWentThroughJpegShowsNone) {
  EXPECT_EQ(jpegPreparedNoiseVariance(grain(1)), 0.0);
  EXPECT_EQ(jpegPreparedNoiseVariance(cv::Mat(480, 640, CV_8UC1, cv::Scalar(100))), 0.0);
}

TEST(JpegNoise, TheRoundingFoundAgainGrowsAsTheQualityFallsAndMatchesTheTrueError) {
  const cv::Mat original = grain(2);
  const auto prepared = [](const cv::Mat& grey) {
    cv::Mat f;
    grey.convertTo(f, CV_32F);
    cv::GaussianBlur(f, f, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REFLECT_101);
    cv::Mat kernel(7, 7, CV_32F, cv::Scalar(-1.0f));
    kernel.at<float>(3, 3) = 48.0f;
    cv::filter2D(f, f, CV_32F, kernel);
    return f;
  };
  double previous = 0.0;
  for (const int quality : {90, 75, 60}) {
    const cv::Mat decoded = throughJpeg(original, quality);
    const double found = jpegPreparedNoiseVariance(decoded);
    // The error JPEG really left, seen through the same filters.
    const cv::Mat error = prepared(decoded) - prepared(original);
    cv::Scalar mean;
    cv::Scalar deviation;
    cv::meanStdDev(error, mean, deviation);
    const double truth = deviation[0] * deviation[0];
    EXPECT_GT(found, previous) << quality;
    EXPECT_GT(found, 0.5 * truth) << quality;
    EXPECT_LT(found, 2.0 * truth) << quality;
    previous = found;
  }
}

}  // namespace
}  // namespace tankside::core
