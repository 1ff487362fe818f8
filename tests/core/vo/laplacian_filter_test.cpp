#include "tankside/core/vo/laplacian_filter.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace tankside::core {
namespace {

cv::Mat randomGrey(cv::Size size, int seed) {
  cv::Mat image(size, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

TEST(LaplacianFilter, KernelIsTableOne) {
  const cv::Mat k = tableOneKernel();
  ASSERT_EQ(k.rows, 7);
  ASSERT_EQ(k.cols, 7);
  EXPECT_EQ(k.at<float>(3, 3), 48.0f);
  EXPECT_EQ(cv::sum(k)[0], 0.0);  // 48 - 48 * 1
  EXPECT_EQ(k.at<float>(0, 0), -1.0f);
  EXPECT_EQ(k.at<float>(6, 2), -1.0f);
}

TEST(LaplacianFilter, BoxFormEqualsFilter2DWithTheLiteralKernel) {
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(37, 23), cv::Size(7, 7)}) {
    const cv::Mat grey = randomGrey(size, size.width);
    cv::Mat reference;
    cv::filter2D(grey, reference, CV_32F, tableOneKernel(), cv::Point(-1, -1), 0.0,
                 cv::BORDER_REFLECT_101);
    const cv::Mat filtered = laplacianOfTableOne(grey);
    ASSERT_EQ(filtered.type(), CV_32FC1);
    ASSERT_EQ(filtered.size(), size);
    // Integer-valued sums well inside float precision: equal up to rounding of the box sum.
    EXPECT_LE(cv::norm(filtered, reference, cv::NORM_INF), 1e-2) << size;
  }
}

TEST(LaplacianFilter, ConstantImageFiltersToZero) {
  const cv::Mat grey(48, 64, CV_8UC1, cv::Scalar(117));
  EXPECT_EQ(cv::norm(laplacianOfTableOne(grey), cv::NORM_INF), 0.0);
}

TEST(LaplacianFilter, GreyAcceptsGreyBgrAndBgraAndRefusesOthers) {
  const cv::Mat bgr(10, 12, CV_8UC3, cv::Scalar(10, 20, 30));
  EXPECT_EQ(toGrey(bgr).type(), CV_8UC1);
  const cv::Mat bgra(10, 12, CV_8UC4, cv::Scalar(10, 20, 30, 255));
  EXPECT_EQ(toGrey(bgra).type(), CV_8UC1);
  EXPECT_THROW(toGrey(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(toGrey(cv::Mat(10, 12, CV_16UC1, cv::Scalar(3))), std::invalid_argument);
  EXPECT_THROW(toGrey(cv::Mat(10, 12, CV_8UC2, cv::Scalar(3))), std::invalid_argument);
}

TEST(LaplacianFilter, ResamplingAveragesBlocks) {
  cv::Mat image(8, 12, CV_32F);
  for (int v = 0; v < 8; ++v)
    for (int u = 0; u < 12; ++u) image.at<float>(v, u) = static_cast<float>(u + 100 * v);
  const cv::Mat small = resampleByFactor(image, 4);
  ASSERT_EQ(small.size(), cv::Size(3, 2));
  // Block (0, 0): u 0..3, v 0..3 -> mean u 1.5, mean v 1.5.
  EXPECT_NEAR(small.at<float>(0, 0), 1.5f + 150.0f, 1e-3);
  EXPECT_NEAR(small.at<float>(1, 2), 9.5f + 550.0f, 1e-3);
  EXPECT_THROW(resampleByFactor(image, 0), std::invalid_argument);
  EXPECT_THROW(resampleByFactor(image, 16), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
