#include "tankside/core/vo/shift_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "tankside/core/vo/prepared_frame.h"
#include "vo_pairs.h"

namespace tankside::core {
namespace {

ShiftEstimate match(const cv::Mat& previous, const cv::Mat& current, const VoOptions& options,
                    const std::optional<Eigen::Vector2d>& predicted = std::nullopt) {
  return estimateShift(prepareFrame(previous, options), prepareFrame(current, options), options,
                       predicted);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double percentile90(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.9 * static_cast<double>(v.size() - 1))];
}

// A translated copy of `image` by (du, dv) with bicubic interpolation (content moves by +d).
cv::Mat translated(const cv::Mat& image, double du, double dv) {
  cv::Mat out;
  const cv::Matx23d move(1, 0, du, 0, 1, dv);
  cv::warpAffine(image, out, move, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  return out;
}

TEST(ShiftEstimator, RefinedMeetsTheSubPixelTargetsOnTheSimulatorFloor) {
  const std::vector<test::ShiftPair> pairs = test::simulatorFloorPairs(40, 11);
  const VoOptions options;
  std::vector<double> errors;
  for (const auto& pair : pairs) {
    const ShiftEstimate e = match(pair.previous, pair.current, options);
    if (!e.valid) continue;
    errors.push_back(std::hypot(e.du_px - pair.du_px, e.dv_px - pair.dv_px));
    EXPECT_NEAR(e.dtheta_rad, pair.dtheta_rad, 2e-3);
    EXPECT_GT(e.covariance_px2(0, 0), 0.0);
    EXPECT_GT(e.covariance_px2.determinant(), 0.0);
  }
  ASSERT_GE(errors.size(), 36u);  // >= 90 % valid
  EXPECT_LE(median(errors), 0.08);
  EXPECT_LE(percentile90(errors), 0.25);
}

TEST(ShiftEstimator, PaperMethodGivesWholeResampledPixelsNearTheTruth) {
  const std::vector<test::ShiftPair> pairs = test::simulatorFloorPairs(12, 12);
  VoOptions options;
  options.method = VoMethod::kPaper;
  for (const auto& pair : pairs) {
    const ShiftEstimate e = match(pair.previous, pair.current, options);
    ASSERT_TRUE(e.valid);
    EXPECT_EQ(std::fmod(e.du_px, options.resample_factor), 0.0);
    EXPECT_EQ(std::fmod(e.dv_px, options.resample_factor), 0.0);
    // Integer peak, plus the rotation's smear over the template: within about one
    // resampled pixel per axis.
    EXPECT_LE(std::abs(e.du_px - pair.du_px), 1.5 * options.resample_factor);
    EXPECT_LE(std::abs(e.dv_px - pair.dv_px), 1.5 * options.resample_factor);
  }
}

TEST(ShiftEstimator, FollowsFastMotionWithThePredictedTemplate) {
  // 30 % of the frame: beyond a centred half-size template's reach in u (25 %).
  const std::vector<test::ShiftPair> pairs = test::simulatorFloorPairs(1, 13, {0.0, 0.0});
  const cv::Mat& previous = pairs[0].previous;
  const cv::Mat current = translated(previous, -0.3 * previous.cols + 0.37, 0.21);
  VoOptions options;
  const ShiftEstimate predicted = match(previous, current, options, Eigen::Vector2d(-190.0, 0.0));
  ASSERT_TRUE(predicted.valid) << predicted.reason;
  EXPECT_NEAR(predicted.du_px, -0.3 * previous.cols + 0.37, 0.1);
  EXPECT_NEAR(predicted.dv_px, 0.21, 0.1);
  const ShiftEstimate centred = match(previous, current, options);
  const bool right = centred.valid && std::abs(centred.du_px - predicted.du_px) < 1.0;
  EXPECT_FALSE(centred.valid && !right) << "a centred template must not report a wrong shift";
}

cv::Mat withNoise(const cv::Mat& image, double sigma_dn, int seed) {
  cv::Mat noisy;
  image.convertTo(noisy, CV_16SC3);
  cv::Mat noise(image.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma_dn);
  noisy += noise;
  noisy.convertTo(noisy, CV_8UC3);
  return noisy;
}

TEST(ShiftEstimator, AgreementWithThePredictedMotionLowersTheCorrelationNeeded) {
  const test::ShiftPair pair = test::simulatorFloorPairs(1, 31, {0.01, 0.2}).front();
  const cv::Mat previous = withNoise(pair.previous, 14.0, 1);
  const cv::Mat current = withNoise(pair.current, 14.0, 2);
  // The fixed threshold: the band between the two thresholds is what this test is about.
  VoOptions options;
  options.noise_score_margin = 0.0;
  options.min_score_floor = options.min_score;
  // With the frames' measured noise setting the threshold, the noisy pair may be answered on
  // its own, and then right.
  const ShiftEstimate noise_judged = match(previous, current, VoOptions{});
  if (noise_judged.valid) {
    EXPECT_LT(std::hypot(noise_judged.du_px - pair.du_px, noise_judged.dv_px - pair.dv_px), 0.1);
  }
  const ShiftEstimate alone = match(previous, current, options);
  ASSERT_FALSE(alone.valid);
  // The band this test is about: below min_score, above min_score_when_predicted.
  ASSERT_LT(alone.score, options.min_score);
  ASSERT_GT(alone.score, options.min_score_when_predicted);
  EXPECT_NE(alone.reason.find("weak match"), std::string::npos) << alone.reason;

  const Eigen::Vector2d truth(pair.du_px, pair.dv_px);
  const ShiftEstimate agreeing =
      match(previous, current, options, truth + Eigen::Vector2d(1.2, -0.8));
  ASSERT_TRUE(agreeing.valid) << agreeing.reason;
  EXPECT_LT(std::hypot(agreeing.du_px - pair.du_px, agreeing.dv_px - pair.dv_px), 0.1);
  const ShiftEstimate disagreeing =
      match(previous, current, options, truth + Eigen::Vector2d(12.0, 0.0));
  EXPECT_FALSE(disagreeing.valid);
}

TEST(ShiftEstimator, TexturelessPairsAreInvalidWithAReason) {
  const VoOptions options;
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(120));
  const ShiftEstimate uniform = match(flat, flat, options);
  EXPECT_FALSE(uniform.valid);
  EXPECT_NE(uniform.reason.find("texture"), std::string::npos) << uniform.reason;

  // Sensor noise on a uniform floor: nothing that stays between frames.
  cv::Mat a = flat.clone();
  cv::Mat b = flat.clone();
  cv::RNG rng(5);
  cv::Mat noise(flat.size(), CV_8UC1);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);
  a += noise;
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);
  b += noise;
  const ShiftEstimate noisy = match(a, b, options);
  EXPECT_FALSE(noisy.valid);
  EXPECT_FALSE(noisy.reason.empty());
}

TEST(ShiftEstimator, PeriodicBricksGiveNoConfidentWrongAnswer) {
  const VoOptions options;
  const cv::Mat wall = test::brickTexture({1200, 900}, {64, 24}, 3);
  int valid = 0;
  int wrong = 0;
  // Shifts near a whole number of bricks (the ambiguous case) and in between.
  for (const cv::Point2d d :
       {cv::Point2d(64.3, 0.2), cv::Point2d(-31.6, 24.4), cv::Point2d(3.3, -1.7),
        cv::Point2d(96.2, 48.1), cv::Point2d(-20.5, 11.9), cv::Point2d(0.4, 23.8)}) {
    const cv::Rect frame(280, 210, 640, 480);
    const cv::Mat previous = wall(frame).clone();
    const cv::Mat current = translated(wall, d.x, d.y)(frame).clone();
    const ShiftEstimate e = match(previous, current, options);
    if (!e.valid) continue;
    ++valid;
    if (std::hypot(e.du_px - d.x, e.dv_px - d.y) > 0.5) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << valid << " valid";
}

TEST(ShiftEstimator, APriorTracksPeriodicBricks) {
  // The motion known to within 2 px (as the pipeline knows it from the vehicle), a fraction of
  // the 64 x 24 px brick: the other periods are no rivals, and every pair is answered right.
  const VoOptions options;
  const cv::Mat wall = test::brickTexture({1200, 900}, {64, 24}, 3);
  const cv::Rect frame(280, 210, 640, 480);
  const double gate_px = 3.72;  // 0.999 chi-square gate (2 dof) of a 1 px sigma
  int valid = 0;
  int wrong = 0;
  int without_prior = 0;
  std::string reasons;
  const std::vector<cv::Point2d> shifts = {{64.3, 0.2},  {-31.6, 24.4}, {3.3, -1.7}, {96.2, 48.1},
                                           {-20.5, 11.9}, {0.4, 23.8},  {128.1, -0.3}, {-64.2, -24.1},
                                           {10.7, 5.2},  {-45.0, 36.6}};
  for (std::size_t k = 0; k < shifts.size(); ++k) {
    const cv::Point2d d = shifts[k];
    const cv::Mat previous = wall(frame).clone();
    const cv::Mat current = translated(wall, d.x, d.y)(frame).clone();
    const Eigen::Vector2d error(k % 2 == 0 ? 1.5 : -1.2, k % 3 == 0 ? -1.3 : 0.9);
    const ShiftPrior prior{Eigen::Vector2d(d.x, d.y) + error, gate_px};
    const ShiftEstimate e =
        estimateShift(prepareFrame(previous, options), prepareFrame(current, options), options, std::nullopt, prior);
    if (match(previous, current, options).valid) ++without_prior;
    if (!e.valid) {
      reasons += e.reason + "; ";
      continue;
    }
    ++valid;
    if (std::hypot(e.du_px - d.x, e.dv_px - d.y) > 0.5) ++wrong;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(valid, 9) << "of 10; without the prior " << without_prior << "; refused: " << reasons;
  // A uniform floor stays refused whatever the prior.
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(90));
  const ShiftEstimate none = estimateShift(prepareFrame(flat, options), prepareFrame(flat, options), options,
                                           std::nullopt, ShiftPrior{Eigen::Vector2d(5.0, 0.0), gate_px});
  EXPECT_FALSE(none.valid);
}

TEST(ShiftEstimator, RefusesFramesOfDifferentSizes) {
  const VoOptions options;
  const cv::Mat a(480, 640, CV_8UC1, cv::Scalar(1));
  const cv::Mat b(240, 320, CV_8UC1, cv::Scalar(1));
  EXPECT_THROW(estimateShift(prepareFrame(a, options), prepareFrame(b, options), options),
               std::invalid_argument);
  EXPECT_THROW(prepareFrame(cv::Mat(20, 20, CV_8UC1, cv::Scalar(1)), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
