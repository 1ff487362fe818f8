#include "tankside/core/vo/sub_template_start.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tankside/core/vo/prepared_frame.h"
#include "vo_pairs.h"

namespace tankside::core {
namespace {

// The previous frame turned by `rotation_rad` (+u towards +v) about its centre and moved by
// `shift` (the centre's content seen at centre + shift).
cv::Mat turned(const cv::Mat& frame, double rotation_rad, const cv::Point2d& shift) {
  return test::turnedAbout(frame, {0.5 * (frame.cols - 1), 0.5 * (frame.rows - 1)}, shift, rotation_rad);
}

TEST(SubTemplateStart, FindsTheTurnAndTheShiftOfATurnedFrame) {
  const cv::Mat previous = test::grainTexture({640, 480}, 3.0, 5);
  const VoOptions options;
  const PreparedFrame a = prepareFrame(previous, options);
  const int factor = options.resample_factor;
  const cv::Rect rect(40, 30, 80, 60);  // the centred template of a 160x120 resampled frame
  const cv::Rect region(rect.x * factor, rect.y * factor, rect.width * factor, rect.height * factor);
  const Eigen::Vector2d pivot(rect.x + 0.5 * (rect.width - 1), rect.y + 0.5 * (rect.height - 1));
  for (const double degrees : {-4.5, -2.0, 0.0, 3.0, 5.0}) {
    const double rotation = degrees * CV_PI / 180.0;
    const cv::Point2d shift(13.4, -7.7);
    const PreparedFrame b = prepareFrame(turned(previous, rotation, shift), options);
    SubTemplateStartOptions sub;
    // The template's centre is the frame's centre here, so the shift is the template's too;
    // handed over a resampled pixel off, as a correlation peak would be.
    const SubTemplateStart start = subTemplateStart(a.resampled, b.resampled, rect, pivot,
                                                    Eigen::Vector2d(shift.x / factor + 0.8, shift.y / factor - 0.6),
                                                    factor, region, a.size, sub);
    EXPECT_TRUE(start.found) << degrees;
    if (!start.found) continue;
    EXPECT_NEAR(start.warp.rotation_rad, rotation, 0.3 * CV_PI / 180.0) << degrees;
    // Where the frame's centre lands, against the truth.
    WarpRefinement as_warp;
    as_warp.warp = start.warp;
    as_warp.centre_px = warpCentre(region, a.size);
    const Eigen::Vector2d middle(319.5, 239.5);
    const Eigen::Vector2d moved = as_warp.map(middle) - middle;
    EXPECT_NEAR(moved.x(), shift.x, 1.5) << degrees;
    EXPECT_NEAR(moved.y(), shift.y, 1.5) << degrees;
  }
}

TEST(SubTemplateStart, AFloorWithoutTextureGivesNoStart) {
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(120));
  cv::Mat noisy;
  cv::Mat noise(flat.size(), CV_16S);
  cv::RNG(3).fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::add(flat, noise, noisy, cv::noArray(), CV_8U);
  cv::Mat other;
  cv::RNG(4).fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::add(flat, noise, other, cv::noArray(), CV_8U);
  const VoOptions options;
  const PreparedFrame a = prepareFrame(noisy, options);
  const PreparedFrame b = prepareFrame(other, options);
  const cv::Rect rect(40, 30, 80, 60);
  const SubTemplateStart start =
      subTemplateStart(a.resampled, b.resampled, rect, Eigen::Vector2d(79.5, 59.5), Eigen::Vector2d::Zero(), 4,
                       cv::Rect(160, 120, 320, 240), a.size, SubTemplateStartOptions{});
  EXPECT_FALSE(start.found);
}

}  // namespace
}  // namespace tankside::core
