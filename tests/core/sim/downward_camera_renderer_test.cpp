#include "tankside/core/sim/downward_camera_renderer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tankside/core/model/angle.h"
#include "tankside/core/sim/floor_texture.h"

namespace tankside::core {
namespace {

FloorTexture smallFloor(std::uint64_t seed = 4) {
  return FloorTexture(FloorTextureOptions::clean(), {0.0, 0.0}, {2.0, 2.0}, seed);
}

cv::Mat toFloatGrey(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey, CV_64F);
  return grey;
}

// The image shift from a to b by phase correlation, in the renderer's convention: a floor
// point at p in `a` is at p + shift in `b`. The convention is taken from a known shift
// first, so the test does not depend on remembering OpenCV's.
cv::Point2d measuredShift(const cv::Mat& a, const cv::Mat& b) {
  const cv::Mat fa = toFloatGrey(a);
  const cv::Mat fb = toFloatGrey(b);
  cv::Mat window;
  cv::createHanningWindow(window, fa.size(), CV_64F);
  cv::Mat reference;
  const cv::Matx23d move_right(1, 0, 3, 0, 1, 0);  // content moves +3 px in u
  cv::warpAffine(fa, reference, move_right, fa.size());
  const double sign = cv::phaseCorrelate(fa, reference, window).x > 0 ? 1.0 : -1.0;
  const cv::Point2d raw = cv::phaseCorrelate(fa, fb, window);
  return raw * sign;
}

TEST(DownwardCameraRenderer, MetresPerPixelFollowsHeightAndFocalLength) {
  DownwardCameraOptions options = DownwardCameraOptions::clean();
  options.height_above_floor_m = 0.3;
  options.focal_px = 600.0;
  EXPECT_DOUBLE_EQ(options.metresPerPixel(), 0.0005);
}

TEST(DownwardCameraRenderer, TrueShiftFollowsThePoseChange) {
  const FloorTexture floor = smallFloor();
  DownwardCameraOptions options = DownwardCameraOptions::clean();
  options.offset_x_m = 0.1;
  const DownwardCameraRenderer renderer(options, floor, 1);
  const double s = options.metresPerPixel();
  const Pose2 a(1.0, 1.0, 0.7);
  // Forward 12 mm and left 5 mm in the body frame: the floor moves down and to the right.
  const Pose2 b = a * Pose2(0.012, 0.005, 0.0);
  const DownwardShift shift = renderer.trueShift(a, b);
  EXPECT_NEAR(shift.dv_px, 0.012 / s, 1e-9);
  EXPECT_NEAR(shift.du_px, 0.005 / s, 1e-9);
  EXPECT_NEAR(shift.dtheta_rad, 0.0, 1e-12);
  // Turning in place about the body origin swings a camera mounted ahead of it sideways.
  const Pose2 turned = a * Pose2(0.0, 0.0, 0.02);
  const DownwardShift turn = renderer.trueShift(a, turned);
  EXPECT_NEAR(turn.dtheta_rad, 0.02, 1e-12);
  const Eigen::Vector2d point_in_new_body = Pose2(0.0, 0.0, 0.02).transformTo({0.1, 0.0});
  EXPECT_NEAR(turn.du_px, -(point_in_new_body.y()) / s, 1e-9);
  EXPECT_NEAR(turn.dv_px, -(point_in_new_body.x() - 0.1) / s, 1e-9);
}

TEST(DownwardCameraRenderer, FramesShiftByTheTrueShift) {
  const FloorTexture floor = smallFloor();
  const DownwardCameraOptions options = DownwardCameraOptions::clean();
  DownwardCameraRenderer renderer(options, floor, 2);
  const Pose2 a(1.0, 1.0, 0.3);
  const Pose2 motions[] = {Pose2(0.006, 0.0, 0.0), Pose2(0.0, -0.004, 0.0), Pose2(0.0071, 0.0033, 0.0),
                           Pose2(-0.0125, 0.002, 0.0)};
  for (const Pose2& motion : motions) {
    const Pose2 b = a * motion;
    const cv::Mat fa = renderer.render(a);
    const cv::Mat fb = renderer.render(b);
    const DownwardShift truth = renderer.trueShift(a, b);
    const cv::Point2d measured = measuredShift(fa, fb);
    EXPECT_NEAR(measured.x, truth.du_px, 0.15) << "motion " << motion.vector().transpose();
    EXPECT_NEAR(measured.y, truth.dv_px, 0.15) << "motion " << motion.vector().transpose();
  }
}

TEST(DownwardCameraRenderer, FloorPointsAppearWherePixelOfSaysAfterRotation) {
  // Render with no noise and compare a patch around a floor point's predicted position in two
  // frames taken with the vehicle turned between them.
  DownwardCameraOptions options = DownwardCameraOptions::clean();
  options.noise_sigma_dn = 0.0;
  options.vignetting = 0.0;
  const FloorTexture floor = smallFloor();
  DownwardCameraRenderer renderer(options, floor, 3);
  const Pose2 a(1.0, 1.0, 0.0);
  const Pose2 b(1.01, 0.995, 0.08);
  const cv::Mat fa = renderer.render(a);
  const cv::Mat fb = renderer.render(b);
  for (const Eigen::Vector2d& world : {Eigen::Vector2d(1.05, 1.1), Eigen::Vector2d(0.95, 0.93)}) {
    const Eigen::Vector2d pa = renderer.pixelOf(a, world);
    const Eigen::Vector2d pb = renderer.pixelOf(b, world);
    const cv::Mat patch = fa(cv::Rect(static_cast<int>(pa.x()) - 10, static_cast<int>(pa.y()) - 10, 21, 21));
    cv::Mat score;
    cv::matchTemplate(fb, patch, score, cv::TM_CCOEFF_NORMED);
    cv::Point best;
    cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
    EXPECT_NEAR(best.x + 10, pb.x(), 1.5);
    EXPECT_NEAR(best.y + 10, pb.y(), 1.5);
  }
}

TEST(DownwardCameraRenderer, VignettingDarkensTheCorners) {
  DownwardCameraOptions options = DownwardCameraOptions::clean();
  options.noise_sigma_dn = 0.0;
  const FloorTexture floor = smallFloor();
  DownwardCameraRenderer renderer(options, floor, 3);
  cv::Mat grey;
  cv::cvtColor(renderer.render(Pose2(1.0, 1.0, 0.0)), grey, cv::COLOR_BGR2GRAY);
  const double centre = cv::mean(grey(cv::Rect(280, 200, 80, 80)))[0];
  const double corner = cv::mean(grey(cv::Rect(0, 0, 80, 80)))[0];
  EXPECT_LT(corner, 0.85 * centre);
}

TEST(DownwardCameraRenderer, MotionBlurSmearsAlongTheMotion) {
  DownwardCameraOptions options = DownwardCameraOptions::clean();
  options.noise_sigma_dn = 0.0;
  options.motion_blur = true;
  options.exposure_s = 0.05;
  const FloorTexture floor = smallFloor();
  DownwardCameraRenderer renderer(options, floor, 3);
  const cv::Mat still = renderer.render(Pose2(1.0, 1.0, 0.0));
  const cv::Mat moving = renderer.render(Pose2(1.0, 1.0, 0.0), {0.2, 0.0});  // 10 px streak in v
  cv::Mat dv_still;
  cv::Mat dv_moving;
  cv::Sobel(toFloatGrey(still), dv_still, CV_64F, 0, 1);
  cv::Sobel(toFloatGrey(moving), dv_moving, CV_64F, 0, 1);
  EXPECT_LT(cv::norm(dv_moving), 0.6 * cv::norm(dv_still));
}

TEST(FloorTexture, IsConcreteLikeAndDeterministicPerSeed) {
  const FloorTexture a = smallFloor(4);
  const FloorTexture b = smallFloor(4);
  const FloorTexture c = smallFloor(5);
  EXPECT_EQ(cv::norm(a.image(), b.image(), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.image(), c.image(), cv::NORM_L1), 0.0);
  cv::Scalar mean;
  cv::Scalar sigma;
  cv::meanStdDev(a.image(), mean, sigma);
  EXPECT_NEAR(mean[0], 128.0, 8.0) << "nearly uniform colour";
  EXPECT_GT(sigma[0], 4.0) << "with texture";
  EXPECT_LT(sigma[0], 25.0);
  EXPECT_EQ(a.image().cols, static_cast<int>(std::ceil((2.0 + 1.2) / 0.001)) + 1);
}

TEST(FloorTexture, RefusesAFloorTooLargeForItsBudget) {
  FloorTextureOptions options = FloorTextureOptions::clean();
  options.max_megatexels = 10.0;
  EXPECT_THROW(FloorTexture(options, {0.0, 0.0}, {10.0, 10.0}, 1), std::invalid_argument);
}

TEST(DownwardCameraRenderer, AltitudeSetsTheTrueScaleAndPitchMovesTheView) {
  const FloorTexture floor = smallFloor();
  const DownwardCameraOptions options = DownwardCameraOptions::clean();
  DownwardCameraRenderer renderer(options, floor, 6);
  const DownwardView higher{0.02, 0.0, 0.0};
  // 2 cm above the calibrated 0.4 m: 5 % more metres per pixel, so a 12 mm move is 5 % fewer
  // pixels than the calibrated scale would say.
  EXPECT_NEAR(renderer.metresPerPixel(higher), 0.42 / options.focal_px, 1e-15);
  const Pose2 a(1.0, 1.0, 0.2);
  const Pose2 b = a * Pose2(0.012, 0.0, 0.0);
  EXPECT_NEAR(renderer.trueShift(a, b, higher, higher).dv_px, 0.012 / renderer.metresPerPixel(higher), 1e-9);
  // Pitching nose up by 1 degree without moving looks further back: the floor seems to move
  // forward, up the image, by height * tan(pitch).
  const DownwardView pitched{0.0, 0.0174533, 0.0};
  const DownwardShift shift = renderer.trueShift(a, a, DownwardView{}, pitched);
  EXPECT_NEAR(shift.dv_px, -0.4 * std::tan(0.0174533) / options.metresPerPixel(), 1e-9);
  EXPECT_NEAR(shift.du_px, 0.0, 1e-9);
  // And the rendered frames agree with that shift.
  const cv::Point2d measured = measuredShift(renderer.render(a), renderer.render(a, {0.0, 0.0}, pitched));
  EXPECT_NEAR(measured.y, shift.dv_px, 0.2);
  EXPECT_NEAR(measured.x, 0.0, 0.2);
}

TEST(DownwardCameraRenderer, TurbidWaterFlickerAndSnowChangeTheFrameCleanDoesNot) {
  const FloorTexture floor = smallFloor();
  DownwardCameraOptions clean = DownwardCameraOptions::clean();
  clean.noise_sigma_dn = 0.0;
  DownwardCameraOptions real;
  real.noise_sigma_dn = 0.0;
  real.auto_exposure = false;
  real.marine_snow_per_frame = 30.0;
  DownwardCameraRenderer a(clean, floor, 1);
  DownwardCameraRenderer b(clean, floor, 1);
  DownwardCameraRenderer c(real, floor, 1);
  const Pose2 pose(1.0, 1.0, 0.0);
  const cv::Mat fa = a.render(pose);
  EXPECT_EQ(cv::norm(fa, b.render(pose), cv::NORM_INF), 0.0);
  cv::Mat grey_clean;
  cv::Mat grey_real;
  cv::cvtColor(fa, grey_clean, cv::COLOR_BGR2GRAY);
  cv::cvtColor(c.render(pose), grey_real, cv::COLOR_BGR2GRAY);
  // Snow: bright specks well above anything the floor has.
  cv::Mat brighter = grey_real - grey_clean;
  double largest = 0.0;
  cv::minMaxLoc(brighter, nullptr, &largest);
  EXPECT_GT(largest, 25.0);
  // Water over 0.8 m of path: the floor's contrast drops (the veil adds a constant). Seen
  // without snow, whose specks would add contrast of their own.
  DownwardCameraOptions water = real;
  water.marine_snow_per_frame = 0.0;
  water.flicker_sigma = 0.0;
  DownwardCameraRenderer d(water, floor, 1);
  cv::Mat grey_water;
  cv::cvtColor(d.render(pose), grey_water, cv::COLOR_BGR2GRAY);
  cv::Scalar mean_clean;
  cv::Scalar sigma_clean;
  cv::Scalar mean_real;
  cv::Scalar sigma_real;
  cv::meanStdDev(grey_clean(cv::Rect(200, 150, 240, 180)), mean_clean, sigma_clean);
  cv::meanStdDev(grey_water(cv::Rect(200, 150, 240, 180)), mean_real, sigma_real);
  EXPECT_LT(sigma_real[0], 0.97 * sigma_clean[0]);
}

TEST(FloorTexture, TilesArePeriodicWithDarkGrout) {
  FloorTextureOptions options = FloorTextureOptions::clean();
  options.pattern = FloorPattern::kTiles;
  options.tile_m = 0.15;
  options.grout_m = 0.004;
  const FloorTexture tiles(options, {0.0, 0.0}, {1.0, 1.0}, 3);
  // Column means: the grout columns, every 150 texels, are far darker than the tiles.
  cv::Mat column_mean;
  cv::reduce(tiles.image(), column_mean, 0, cv::REDUCE_AVG, CV_64F);
  const double grout = column_mean.at<double>(0, 301);
  const double tile = column_mean.at<double>(0, 375);
  EXPECT_LT(grout, tile - 30.0);
  EXPECT_NEAR(column_mean.at<double>(0, 451), grout, 8.0) << "the next grout line, one tile later";
}

TEST(FloorTexture, SeamsAndUnevennessAreOffWhenClean) {
  FloorTextureOptions real;
  real.pattern = FloorPattern::kConcrete;
  const FloorTexture a(real, {0.0, 0.0}, {2.0, 2.0}, 4);
  const FloorTexture b(FloorTextureOptions::clean(), {0.0, 0.0}, {2.0, 2.0}, 4);
  EXPECT_GT(cv::norm(a.image(), b.image(), cv::NORM_L1), 0.0);
  cv::Scalar mean;
  cv::Scalar sigma;
  cv::meanStdDev(a.image(), mean, sigma);
  EXPECT_NEAR(mean[0], 128.0, 15.0);
}

}  // namespace
}  // namespace tankside::core
