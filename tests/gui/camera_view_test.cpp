#include "camera_view.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "gui_test_support.h"
#include "image_conversion.h"

namespace tankside::gui {
namespace {

TEST(ImageConversion, KeepsColourChannelsInOrder) {
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 200, 30));  // B, G, R
  const QImage image = toQImage(bgr);
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.width(), 3);
  EXPECT_EQ(qRed(image.pixel(1, 1)), 30);
  EXPECT_EQ(qGreen(image.pixel(1, 1)), 200);
  EXPECT_EQ(qBlue(image.pixel(1, 1)), 10);
  cv::Mat grey(4, 4, CV_8UC1, cv::Scalar(77));
  EXPECT_EQ(qGray(toQImage(grey).pixel(0, 0)), 77);
  EXPECT_TRUE(toQImage(cv::Mat()).isNull());
  EXPECT_TRUE(toQImage(cv::Mat(2, 2, CV_32FC1)).isNull());
}

TEST(CameraView, PaintsTheFrameAndMarksItStale) {
  CameraView view("Forward camera");
  view.resize(320, 240);
  view.setStaleAfterMs(50);
  EXPECT_TRUE(view.isStale());
  cv::Mat green(240, 320, CV_8UC3, cv::Scalar(0, 255, 0));
  view.setFrame(toQImage(green), core::Stamp::fromSeconds(1.5));
  EXPECT_FALSE(view.isStale());
  const QImage shown = view.grab().toImage();
  EXPECT_EQ(qGreen(shown.pixel(160, 200)), 255);
  EXPECT_LT(qRed(shown.pixel(160, 200)), 10);
  QTest::qWait(80);
  EXPECT_TRUE(view.isStale());
  view.clearFrame();
  EXPECT_FALSE(view.hasFrame());
}

}  // namespace
}  // namespace tankside::gui
