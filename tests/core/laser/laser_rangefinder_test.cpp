#include "tankside/core/laser/laser_rangefinder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "rendered_laser_frame.h"
#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::core {
namespace {

using testing::renderFrom;
using testing::renderWall;

double trueDepthAt(const std::vector<double>& depths, double u) {
  const std::size_t i = static_cast<std::size_t>(std::floor(u));
  const double f = u - std::floor(u);
  return depths[i] * (1.0 - f) + depths[std::min(i + 1, depths.size() - 1)] * f;
}

struct Errors {
  int valid = 0;
  double within_two_sigma = 0.0;  // share of valid segments whose error is within 2 sigma_m
  double worst_relative = 0.0;
  double median_relative = 0.0;
};

Errors errorsOf(const LaserScan& scan, const std::vector<double>& depths) {
  Errors e;
  std::vector<double> rel;
  for (const LaserSegment& s : scan.segments) {
    if (!s.valid()) continue;
    ++e.valid;
    const double truth = trueDepthAt(depths, s.centre_column_px);
    rel.push_back(std::abs(s.depth_m - truth) / truth);
    e.within_two_sigma += std::abs(s.depth_m - truth) <= 2.0 * s.sigma_m ? 1.0 : 0.0;
  }
  if (e.valid > 0) e.within_two_sigma /= e.valid;
  if (!rel.empty()) {
    std::sort(rel.begin(), rel.end());
    e.worst_relative = rel.back();
    e.median_relative = rel[rel.size() / 2];
  }
  return e;
}

// The lasers as bright as in the accuracy study (rangefinder_accuracy_study.h): seen at 5 m
// in clear water, saturated up close.
ForwardCameraOptions camera() {
  ForwardCameraOptions o = ForwardCameraOptions::clean();
  o.glint_rate_hz = 0.0;
  o.laser.peak_dn_at_1m = 2500.0;
  return o;
}

TEST(LaserRangefinder, FlatWallAtKnownDistances) {
  const ForwardCameraOptions options = camera();
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  for (double depth : {0.4, 1.0, 2.0, 3.0, 4.5}) {
    const auto frame = renderWall(options, depth);
    const LaserScan scan = rangefinder.measure(frame.image);
    ASSERT_EQ(scan.segments.size(), 23u);
    const Errors e = errorsOf(scan, frame.true_depth_m);
    EXPECT_EQ(e.valid, 23) << "at " << depth << " m";
    // Far away a 1 % depth error is a tenth of a pixel of separation (12 px at 4.5 m).
    EXPECT_LT(e.median_relative, depth < 4.0 ? 0.005 : 0.015) << "at " << depth << " m";
    EXPECT_LT(e.worst_relative, depth < 4.0 ? 0.02 : 0.04) << "at " << depth << " m";
    EXPECT_GE(e.within_two_sigma, 0.8) << "at " << depth << " m";
    for (const LaserSegment& s : scan.segments) {
      if (!s.valid()) continue;
      // Formats: range is depth / cos(bearing); bearings fall from left to right.
      EXPECT_NEAR(s.range_m, s.depth_m / std::cos(s.bearing_rad), 1e-9);
      EXPECT_GT(s.sigma_m, 0.0);
      EXPECT_NEAR(s.lower_row_px - s.upper_row_px, s.separation_px, 1e-9);
    }
    EXPECT_GT(scan.segments.front().bearing_rad, 0.0);
    EXPECT_LT(scan.segments.back().bearing_rad, 0.0);
  }
}

TEST(LaserRangefinder, DefaultSimulatedLasersOutToTwoAndAHalfMetres) {
  ForwardCameraOptions options = camera();
  options.laser.peak_dn_at_1m = ForwardCameraOptions::clean().laser.peak_dn_at_1m;
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  for (double depth : {0.6, 1.5, 2.5}) {
    const auto frame = renderWall(options, depth);
    const Errors e = errorsOf(rangefinder.measure(frame.image), frame.true_depth_m);
    EXPECT_EQ(e.valid, 23) << "at " << depth << " m";
    EXPECT_LT(e.median_relative, 0.005) << "at " << depth << " m";
  }
}

TEST(LaserRangefinder, SigmaGrowsWithTheSquareOfDepth) {
  // Eq. (9): sigma_z = z^2 / (f b) sigma_sep; with a similar separation sigma at both
  // distances, four times the depth gives roughly sixteen times the sigma.
  const ForwardCameraOptions options = camera();
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  auto medianSigma = [&](double depth) {
    const LaserScan scan = rangefinder.measure(renderWall(options, depth).image);
    std::vector<double> sigmas;
    for (const LaserSegment& s : scan.segments) {
      if (s.valid()) sigmas.push_back(s.sigma_m / (s.depth_m * s.depth_m));
    }
    std::sort(sigmas.begin(), sigmas.end());
    return sigmas[sigmas.size() / 2];
  };
  const double near_ratio = medianSigma(0.6);
  const double far_ratio = medianSigma(2.4);
  EXPECT_NEAR(far_ratio / near_ratio, 1.0, 0.6);
}

TEST(LaserRangefinder, SlantedWall) {
  const ForwardCameraOptions options = camera();
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  const auto frame = renderWall(options, 1.8, 3.5, 0.6);  // 34 degrees off the normal
  const Errors e = errorsOf(rangefinder.measure(frame.image), frame.true_depth_m);
  EXPECT_GE(e.valid, 20);
  EXPECT_LT(e.median_relative, 0.005);
  EXPECT_LT(e.worst_relative, 0.03);
}

TEST(LaserRangefinder, CornerSegmentsAreRightOrSayWhy) {
  // The room's north-east corner, seen from 2 m: a line that bends in the image.
  const ForwardCameraOptions options = camera();
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  const auto frame = renderFrom(options, Pose2(7.4, 5.4, 0.785));
  const LaserScan scan = rangefinder.measure(frame.image);
  int valid = 0;
  for (const LaserSegment& s : scan.segments) {
    if (!s.valid()) {
      EXPECT_NE(s.validity, SegmentValidity::kNoLine) << "segment " << s.index;
      continue;
    }
    ++valid;
    const double truth = trueDepthAt(frame.true_depth_m, s.centre_column_px);
    // Where the corner falls inside a segment the lines bend; the fit across the segment
    // may then miss by more, but never grossly.
    EXPECT_LT(std::abs(s.depth_m - truth) / truth, 0.05) << "segment " << s.index;
  }
  EXPECT_GE(valid, 19);
}

TEST(LaserRangefinder, OneLineAloneIsNotARange) {
  ForwardCameraOptions options = camera();
  options.laser.lower_power_ratio = 0.0;  // the lower laser is off
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  for (double depth : {0.8, 2.0}) {
    const LaserScan scan = rangefinder.measure(renderWall(options, depth).image);
    for (const LaserSegment& s : scan.segments) {
      EXPECT_FALSE(s.valid()) << "segment " << s.index << " at " << depth << " m";
      EXPECT_EQ(s.validity, SegmentValidity::kOneLine) << "segment " << s.index;
    }
  }
}

TEST(LaserRangefinder, GlintsDoNotMoveTheLines) {
  ForwardCameraOptions options = camera();
  options.glint_rate_hz = 600.0;  // twenty glints on the lines in every frame
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  const auto frame = renderWall(options, 1.5);
  const Errors e = errorsOf(rangefinder.measure(frame.image), frame.true_depth_m);
  EXPECT_GE(e.valid, 22);
  EXPECT_LT(e.median_relative, 0.005);
  EXPECT_LT(e.worst_relative, 0.03);
}

TEST(LaserRangefinder, BlackFrameHasNoLine) {
  const ForwardCameraOptions options = camera();
  for (LaserMethod method : {LaserMethod::kRefined, LaserMethod::kPaper}) {
    LaserRangefinderOptions laser;
    laser.method = method;
    LaserRangefinder rangefinder(options.camera(), laser);
    const LaserScan scan = rangefinder.measure(cv::Mat::zeros(480, 640, CV_8UC3));
    ASSERT_EQ(scan.segments.size(), 23u);
    for (const LaserSegment& s : scan.segments) {
      EXPECT_FALSE(s.valid());
      EXPECT_TRUE(s.validity == SegmentValidity::kNoLine || s.validity == SegmentValidity::kOutsideImage)
          << segmentValidityName(s.validity);
    }
  }
}

TEST(LaserRangefinder, SaturatedFrameHasNoLine) {
  const ForwardCameraOptions options = camera();
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  const LaserScan scan = rangefinder.measure(cv::Mat(480, 640, CV_8UC3, cv::Scalar(255, 255, 255)));
  EXPECT_EQ(scan.validCount(), 0u);
  const LaserScan green = rangefinder.measure(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 255, 0)));
  EXPECT_EQ(green.validCount(), 0u);
}

TEST(LaserRangefinder, LasersOffNeverGiveARange) {
  ForwardCameraOptions options = camera();
  options.laser.peak_dn_at_1m = 0.0;
  options.caustics = 1.0;
  options.green_distractors = 40;
  options.water_depth_m = 0.6;
  options.surface_brightness = 4.0;
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  for (double depth : {0.6, 1.5, 3.0}) {
    EXPECT_EQ(rangefinder.measure(renderWall(options, depth).image).validCount(), 0u) << depth;
  }
}

TEST(LaserRangefinder, RefusesAFrameOfTheWrongSizeOrType) {
  const ForwardCameraOptions options = camera();
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  try {
    rangefinder.measure(cv::Mat::zeros(240, 320, CV_8UC3));
    FAIL() << "a 320x240 frame was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  EXPECT_THROW(rangefinder.measure(cv::Mat::zeros(480, 640, CV_8UC1)), std::invalid_argument);
}

TEST(LaserRangefinder, PaperMethodWorksOnAClearFrameInAir) {
  ForwardCameraOptions options = camera();
  options.attenuation_per_m = 0.0;
  options.backscatter = 0.0;
  options.ambient_dn = 40.0;
  LaserRangefinderOptions laser;
  laser.method = LaserMethod::kPaper;
  LaserRangefinder rangefinder(options.camera(), laser);
  const auto frame = renderWall(options, 1.5);
  const LaserScan scan = rangefinder.measure(frame.image);
  EXPECT_EQ(scan.method, LaserMethod::kPaper);
  const Errors e = errorsOf(scan, frame.true_depth_m);
  EXPECT_GE(e.valid, 20);
  // Integer rows and means of maxima: about the seed paper's own accuracy, not better.
  EXPECT_LT(e.median_relative, 0.1);
}

TEST(LaserRangefinder, PaperMethodIsFooledByTheBrightSurface) {
  // Under water the green plane sees the lit surface brighter than the lines; the refined
  // method on the same frame is not fooled.
  ForwardCameraOptions options = camera();
  options.water_depth_m = 0.55;
  options.surface_brightness = 4.0;
  options.ambient_dn = 110.0;
  const auto frame = renderWall(options, 2.5);
  LaserRangefinderOptions paper;
  paper.method = LaserMethod::kPaper;
  const Errors paper_errors = errorsOf(LaserRangefinder(options.camera(), paper).measure(frame.image), frame.true_depth_m);
  const Errors refined_errors =
      errorsOf(LaserRangefinder(options.camera(), LaserRangefinderOptions{}).measure(frame.image), frame.true_depth_m);
  EXPECT_GT(paper_errors.median_relative, 0.2);
  EXPECT_EQ(refined_errors.valid, 23);
  EXPECT_LT(refined_errors.median_relative, 0.005);
}

TEST(LaserRangefinder, ScanInTheBodyFrame) {
  const ForwardCameraOptions options = camera();
  LaserRangefinderOptions laser;
  LaserRangefinder rangefinder(options.camera(), laser);
  const auto frame = renderWall(options, 1.2);
  const LaserScan scan = rangefinder.measure(frame.image);
  const RangeScan body = scan.toRangeScan(laser.mounting, 8.0);
  ASSERT_EQ(body.readings.size(), scan.segments.size());
  for (std::size_t i = 0; i < body.readings.size(); ++i) {
    if (!scan.segments[i].valid()) continue;
    ASSERT_TRUE(body.readings[i].valid);
    // The wall is 1.2 m ahead of the camera, which sits 0.25 m ahead of the body origin.
    EXPECT_NEAR(body.pointOf(i).x(), 1.2 + laser.mounting.offset_x_m, 0.02);
  }
}

TEST(LaserParameters, RegistryRoundTripAndRefusals) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  registry.applyAssignment("laser.method=paper");
  registry.applyAssignment("laser.segments=31");
  registry.applyAssignment("laser.baseline_m=0.12");
  const LaserRangefinderOptions o = laserOptionsFrom(registry);
  EXPECT_EQ(o.method, LaserMethod::kPaper);
  EXPECT_EQ(o.segments, 31);
  EXPECT_DOUBLE_EQ(o.baseline_m, 0.12);
  EXPECT_THROW(registry.applyAssignment("laser.segments=0"), ParameterError);
  registry.applyAssignment("laser.min_depth_m=5");
  registry.applyAssignment("laser.max_depth_m=4");
  EXPECT_THROW(laserOptionsFrom(registry), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
