#include "tankside/core/camera/camera_model.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "tankside/core/camera/normalised_coordinate_map.h"

namespace tankside::core {
namespace {

// Barrel distortion of the size a small underwater housing camera shows.
CameraModel realisticCamera() {
  CameraIntrinsics k;
  k.fx_px = 561.3;
  k.fy_px = 558.9;
  k.cx_px = 322.4;
  k.cy_px = 236.8;
  PlumbBobDistortion d;
  d.k1 = -0.28;
  d.k2 = 0.09;
  d.p1 = 0.0012;
  d.p2 = -0.0007;
  d.k3 = -0.01;
  return CameraModel(k, d);
}

cv::Matx33d cameraMatrix(const CameraModel& c) {
  const auto& k = c.intrinsics();
  return {k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0};
}

std::vector<double> distortionVector(const CameraModel& c) {
  const auto& d = c.distortion();
  return {d.k1, d.k2, d.p1, d.p2, d.k3};
}

TEST(CameraModel, DistortPointMatchesOpenCvProjectPoints) {
  const CameraModel camera = realisticCamera();
  std::vector<cv::Point3d> points;
  for (double x = -0.65; x <= 0.65; x += 0.13) {
    for (double y = -0.5; y <= 0.5; y += 0.1) points.emplace_back(x, y, 1.0);
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), cameraMatrix(camera),
                    distortionVector(camera), projected);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d mine = camera.distortPoint({points[i].x, points[i].y});
    EXPECT_NEAR(mine.x(), projected[i].x, 1e-9) << "point " << i;
    EXPECT_NEAR(mine.y(), projected[i].y, 1e-9) << "point " << i;
  }
}

TEST(CameraModel, UndistortPointMatchesOpenCvUndistortPoints) {
  const CameraModel camera = realisticCamera();
  std::vector<cv::Point2d> pixels;
  for (double u = 0.0; u <= 639.0; u += 71.0) {
    for (double v = 0.0; v <= 479.0; v += 59.875) pixels.emplace_back(u, v);
  }
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(pixels, normalised, cameraMatrix(camera), distortionVector(camera),
                      cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2d mine = camera.undistortPoint({pixels[i].x, pixels[i].y});
    EXPECT_NEAR(mine.x(), normalised[i].x, 1e-7) << "pixel " << pixels[i];
    EXPECT_NEAR(mine.y(), normalised[i].y, 1e-7) << "pixel " << pixels[i];
  }
}

TEST(CameraModel, UndistortInvertsDistortOverTheWholeImage) {
  const CameraModel camera = realisticCamera();
  double worst_px = 0.0;
  for (int v = -20; v < 500; v += 13) {
    for (int u = -20; u < 660; u += 17) {
      const Eigen::Vector2d pixel(u, v);
      const Eigen::Vector2d back = camera.distortPoint(camera.undistortPoint(pixel));
      worst_px = std::max(worst_px, (back - pixel).norm());
    }
  }
  EXPECT_LT(worst_px, 1e-8);
}

TEST(CameraModel, DistortionMovesCornersInwardForBarrelLens) {
  const CameraModel camera = realisticCamera();
  const Eigen::Vector2d n(0.55, 0.42);
  const Eigen::Vector2d ideal = camera.normalisedToIdealPixel(n);
  const Eigen::Vector2d distorted = camera.distortPoint(n);
  EXPECT_LT(distorted.x(), ideal.x() - 10.0);
  EXPECT_LT(distorted.y(), ideal.y() - 5.0);
  EXPECT_TRUE(camera.undistortToIdealPixel(distorted).isApprox(ideal, 1e-9));
}

TEST(CameraModel, RejectsUnusableIntrinsics) {
  CameraIntrinsics k;
  k.fx_px = 0.0;
  EXPECT_THROW(CameraModel(k, {}), std::invalid_argument);
  k = {};
  k.width_px = 1;
  EXPECT_THROW(CameraModel(k, {}), std::invalid_argument);
  PlumbBobDistortion d;
  d.k2 = std::numeric_limits<double>::quiet_NaN();
  try {
    CameraModel(CameraIntrinsics{}, d);
    ADD_FAILURE() << "NaN k2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k2"), std::string::npos) << e.what();
  }
}

TEST(NormalisedCoordinateMap, HoldsTheUndistortedRayOfEachPixelCentre) {
  const CameraModel camera = realisticCamera();
  const cv::Mat full = normalisedCoordinateMap(camera, 1);
  ASSERT_EQ(full.rows, 480);
  ASSERT_EQ(full.cols, 640);
  const cv::Vec2f at = full.at<cv::Vec2f>(400, 30);
  const Eigen::Vector2d expected = camera.undistortPoint({30.0, 400.0});
  EXPECT_NEAR(at[0], expected.x(), 1e-6);
  EXPECT_NEAR(at[1], expected.y(), 1e-6);

  const cv::Mat half = normalisedCoordinateMap(camera, 2);
  ASSERT_EQ(half.rows, 240);
  ASSERT_EQ(half.cols, 320);
  const cv::Vec2f block = half.at<cv::Vec2f>(10, 20);
  const Eigen::Vector2d block_expected = camera.undistortPoint({40.5, 20.5});
  EXPECT_NEAR(block[0], block_expected.x(), 1e-6);
  EXPECT_NEAR(block[1], block_expected.y(), 1e-6);
  EXPECT_THROW(normalisedCoordinateMap(camera, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
