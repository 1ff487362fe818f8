#include "tankside/core/sim/forward_camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim_test_scenarios.h"

namespace tankside::core {
namespace {

// A large room whose far wall (x = 20) stands square to the camera at a chosen depth.
struct WallAtDepth {
  explicit WallAtDepth(double depth_m, const ForwardCameraOptions& options = {})
      : tank(test::boxScenario(20.0, 20.0, Pose2(10.0, 10.0, 0.0))),
        pose(20.0 - depth_m - options.offset_x_m, 10.0, 0.0) {}
  TankGeometry tank;
  Pose2 pose;
};

struct LineRow {
  double row_px = 0.0;  // distorted, sub-pixel
  double peak = 0.0;    // above the local background
  double sigma_px = 0.0;
};

// The laser line in one image column, found the way a rangefinder would: the strongest
// green ridge within [first, last), then the centroid of the green profile above a linear
// background fitted just outside the line on both sides.
std::optional<LineRow> findLine(const cv::Mat& image, int u, int first, int last) {
  auto green = [&](int v) {
    return static_cast<double>(image.at<cv::Vec3b>(std::clamp(v, 0, image.rows - 1), u)[1]);
  };
  const int half = 7;
  int best = -1;
  double best_ridge = -1e9;
  for (int v = std::max(first, 0); v < std::min(last, image.rows); ++v) {
    const double ridge = green(v) - 0.5 * (green(v - 10) + green(v + 10));
    if (ridge > best_ridge) {
      best_ridge = ridge;
      best = v;
    }
  }
  if (best - 3 * half < 0 || best + 3 * half >= image.rows) return std::nullopt;
  auto sideLevel = [&](int centre, int direction) {
    std::vector<double> values;
    for (int i = half + 2; i <= half + 4; ++i) values.push_back(green(centre + direction * i));
    std::sort(values.begin(), values.end());
    return values[1];
  };
  double centre = best;
  double sum = 0.0;
  double second = 0.0;
  double peak = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    const int c = static_cast<int>(std::lround(centre));
    const double above = sideLevel(c, -1);
    const double below = sideLevel(c, +1);
    auto background = [&](int v) { return above + (below - above) * (v - c + half + 3) / (2.0 * half + 6); };
    peak = green(c) - background(c);
    sum = 0.0;
    double moment = 0.0;
    second = 0.0;
    for (int v = c - half; v <= c + half; ++v) {
      const double w = std::max(0.0, green(v) - background(v));
      sum += w;
      moment += w * v;
      second += w * v * v;
    }
    if (sum <= 0.0) return std::nullopt;
    centre = moment / sum;
  }
  if (peak < 8.0) return std::nullopt;
  return LineRow{centre, peak, std::sqrt(std::max(0.0, second / sum - centre * centre))};
}

struct SeparationCheck {
  std::vector<double> error_px;  // measured minus true separation, undistorted pixels
  std::vector<double> depth_m;   // b * fy / measured separation
  int columns = 0;
};

SeparationCheck measureSeparations(const ForwardCameraRenderer& renderer, const cv::Mat& image,
                                   double true_depth_m) {
  const CameraModel& camera = renderer.camera();
  const double fy = camera.intrinsics().fy_px;
  const double baseline = renderer.options().laser.baseline_m;
  SeparationCheck check;
  for (int u = 40; u < image.cols - 40; u += 8) {
    ++check.columns;
    // The optical axis crosses this column at about the principal point's row.
    const int split = static_cast<int>(camera.distortPoint({camera.idealPixelToNormalised({u, 0}).x(), 0.0}).y());
    const auto upper = findLine(image, u, split - 120, split);
    const auto lower = findLine(image, u, split, split + 120);
    if (!upper || !lower) continue;
    const Eigen::Vector2d nu = camera.undistortPoint({u, upper->row_px});
    const Eigen::Vector2d nl = camera.undistortPoint({u, lower->row_px});
    const double separation = fy * (nl.y() - nu.y());
    check.error_px.push_back(separation - fy * baseline / true_depth_m);
    check.depth_m.push_back(baseline * fy / separation);
  }
  return check;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

ForwardCameraOptions cleanOptions() {
  ForwardCameraOptions options = ForwardCameraOptions::clean();
  options.noise_sigma_dn = 0.0;
  options.glint_rate_hz = 0.0;
  // Geometry alone: lasers in a dark tank. Walls, light and noise are the next tests'.
  options.wall_contrast = 0.0;
  options.ambient_dn = 0.0;
  return options;
}

// A faint line's centroid is limited by 8-bit quantisation (a 28-count peak at 3 m moves its
// centroid by up to ~0.05 px), which is the estimator's problem, not the geometry's; the
// geometry tests use a stronger laser.
ForwardCameraOptions geometryOptions() {
  ForwardCameraOptions options = cleanOptions();
  options.laser.peak_dn_at_1m = 3000.0;
  return options;
}

class ForwardLaserDepth : public ::testing::TestWithParam<double> {};

TEST_P(ForwardLaserDepth, LineSeparationGivesTheTrueDepthWithinATenthOfAPixel) {
  const double depth = GetParam();
  const ForwardCameraOptions options = geometryOptions();
  WallAtDepth scene(depth, options);
  ForwardCameraRenderer renderer(options, scene.tank, 42);
  const cv::Mat image = renderer.render(scene.pose);
  const std::vector<double> truth = renderer.trueDepths(scene.pose);
  for (double z : truth) ASSERT_NEAR(z, depth, 1e-9) << "a square wall has one depth";

  const SeparationCheck check = measureSeparations(renderer, image, depth);
  ASSERT_GE(check.error_px.size(), static_cast<std::size_t>(check.columns * 9 / 10))
      << "both lines are found in nearly every column";
  const double fy = options.intrinsics.fy_px;
  const double depth_tolerance = depth * depth / (fy * options.laser.baseline_m) * 0.1;
  for (std::size_t i = 0; i < check.error_px.size(); ++i) {
    EXPECT_LT(std::abs(check.error_px[i]), 0.1) << "column sample " << i << " at depth " << depth;
    EXPECT_NEAR(check.depth_m[i], depth, depth_tolerance);
  }
  EXPECT_LT(std::abs(median(check.error_px)), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Depths, ForwardLaserDepth, ::testing::Values(0.6, 1.0, 2.0, 3.0));

TEST(ForwardCameraRenderer, WithNoiseAndGlintsTheMedianSeparationStaysWithinATenthOfAPixel) {
  const ForwardCameraOptions options = ForwardCameraOptions::clean();  // defaults: noise, glints, the works
  WallAtDepth scene(1.5, options);
  ForwardCameraRenderer renderer(options, scene.tank, 9);
  for (int frame = 0; frame < 3; ++frame) {
    const SeparationCheck check = measureSeparations(renderer, renderer.render(scene.pose), 1.5);
    ASSERT_GE(check.error_px.size(), static_cast<std::size_t>(check.columns * 8 / 10));
    EXPECT_LT(std::abs(median(check.error_px)), 0.1);
  }
}

TEST(ForwardCameraRenderer, TiltedWallDepthVariesAcrossTheImageAsTheTruthSays) {
  // The camera looks at a corner of the room at 30 degrees: depth changes along the line.
  const ForwardCameraOptions options = geometryOptions();
  const TankGeometry tank(test::boxScenario(4.0, 4.0, Pose2(2.0, 2.0, 0.0)));
  const Pose2 pose(1.5, 2.0, 0.5);
  ForwardCameraRenderer renderer(options, tank, 1);
  const cv::Mat image = renderer.render(pose);
  const std::vector<double> truth = renderer.trueDepths(pose);
  const CameraModel& camera = renderer.camera();
  const double fy = camera.intrinsics().fy_px;
  int checked = 0;
  for (int u = 60; u < image.cols - 60; u += 20) {
    const int split = static_cast<int>(camera.distortPoint({camera.idealPixelToNormalised({u, 0}).x(), 0.0}).y());
    const auto upper = findLine(image, u, split - 120, split);
    const auto lower = findLine(image, u, split, split + 120);
    ASSERT_TRUE(upper && lower) << "column " << u;
    const Eigen::Vector2d nu = camera.undistortPoint({u, upper->row_px});
    const Eigen::Vector2d nl = camera.undistortPoint({u, lower->row_px});
    const double separation = fy * (nl.y() - nu.y());
    // The truth is per undistorted column; look it up at the line's own x.
    const double x = 0.5 * (nu.x() + nl.x());
    const double ideal_u = x * camera.intrinsics().fx_px + camera.intrinsics().cx_px;
    const int left = static_cast<int>(std::floor(ideal_u));
    const double t = ideal_u - left;
    const double z = (1 - t) * truth[left] + t * truth[left + 1];
    EXPECT_NEAR(separation, fy * options.laser.baseline_m / z, 0.1) << "column " << u;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(ForwardCameraRenderer, NoLineWhereTheWallIsBeyondRange) {
  ForwardCameraOptions options = cleanOptions();
  options.laser.max_range_m = 1.0;
  WallAtDepth scene(1.5, options);
  ForwardCameraRenderer renderer(options, scene.tank, 3);
  const cv::Mat image = renderer.render(scene.pose);
  for (int u = 40; u < image.cols - 40; u += 16) {
    EXPECT_FALSE(findLine(image, u, 120, 238).has_value()) << "column " << u;
  }
  for (double z : renderer.trueDepths(scene.pose)) EXPECT_TRUE(std::isnan(z));
}

TEST(ForwardCameraRenderer, LinesWidenAndDimWithDistanceAndSaturateUpClose) {
  const ForwardCameraOptions options = cleanOptions();
  auto centreLine = [&](double depth) {
    WallAtDepth scene(depth, options);
    ForwardCameraRenderer renderer(options, scene.tank, 5);
    const cv::Mat image = renderer.render(scene.pose);
    return std::make_pair(*findLine(image, 320, 120, 238), image);
  };
  const auto [near_line, near_image] = centreLine(0.8);
  const auto [far_line, far_image] = centreLine(3.0);
  EXPECT_GT(far_line.sigma_px, 1.25 * near_line.sigma_px);
  EXPECT_LT(far_line.peak, 0.5 * near_line.peak);
  const auto [close_line, close_image] = centreLine(0.35);
  const cv::Vec3b core = close_image.at<cv::Vec3b>(static_cast<int>(std::lround(close_line.row_px)), 320);
  EXPECT_EQ(core[1], 255) << "green saturates close to the camera";
  EXPECT_GT(core[0], 150) << "and bleeds towards white";
}

TEST(ForwardCameraRenderer, TurbidWaterDimsTheLines) {
  ForwardCameraOptions clear = cleanOptions();
  ForwardCameraOptions turbid = cleanOptions();
  turbid.attenuation_per_m = 0.8;
  WallAtDepth scene(2.5, clear);
  ForwardCameraRenderer a(clear, scene.tank, 5);
  ForwardCameraRenderer b(turbid, scene.tank, 5);
  const auto line_clear = findLine(a.render(scene.pose), 320, 120, 238);
  const auto line_turbid = findLine(b.render(scene.pose), 320, 120, 238);
  ASSERT_TRUE(line_clear.has_value());
  if (line_turbid) {
    EXPECT_LT(line_turbid->peak, 0.4 * line_clear->peak);
  }
}

TEST(ForwardCameraRenderer, SameSeedSameFrameDifferentSeedDifferentNoise) {
  const ForwardCameraOptions options = ForwardCameraOptions::clean();
  WallAtDepth scene(2.0, options);
  ForwardCameraRenderer a(options, scene.tank, 77);
  ForwardCameraRenderer b(options, scene.tank, 77);
  ForwardCameraRenderer c(options, scene.tank, 78);
  const cv::Mat fa = a.render(scene.pose);
  const cv::Mat fb = b.render(scene.pose);
  const cv::Mat fc = c.render(scene.pose);
  EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fa, fc, cv::NORM_L1), 0.0);
}

TEST(ForwardCameraRenderer, RefusesBadOptions) {
  ForwardCameraOptions options = ForwardCameraOptions::clean();
  options.laser.baseline_m = 0.0;
  const TankGeometry tank(test::boxScenario(4.0, 4.0, Pose2(2.0, 2.0, 0.0)));
  EXPECT_THROW(ForwardCameraRenderer(options, tank, 1), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
