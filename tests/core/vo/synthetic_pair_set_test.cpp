// The visual odometry on a set of synthetic textured pairs with known motion and the imaging
// troubles a real downward camera has: sensor noise, blur, JPEG, an uneven lamp, low contrast,
// motion up to 15 % of the frame with a few degrees of turn; a periodic brick floor; a floor
// without texture. Every pair is made from fixed seeds, so the rates asserted here are exact
// figures of this set (printed as a table by the test), not estimates.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/vo/prepared_frame.h"
#include "tankside/core/vo/shift_estimator.h"
#include "vo_pairs.h"

namespace tankside::core {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

// A floor texture: noise summed over a few scales (sand, concrete grain, stains).
cv::Mat floorTexture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  for (const double sigma : {1.0, 2.5, 6.0, 15.0}) {
    cv::Mat noise(size, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    cv::GaussianBlur(noise, noise, cv::Size(), sigma);
    cv::Scalar mean;
    cv::Scalar deviation;
    cv::meanStdDev(noise, mean, deviation);
    sum += noise * (1.0 / deviation[0]);
  }
  cv::Mat out;
  sum.convertTo(out, CV_8U, 18.0, 128.0);
  return out;
}

struct Trouble {
  double noise_dn = 0.0;
  double blur_sigma_px = 0.0;
  int jpeg_quality = 0;        // 0: none
  double gradient = 0.0;       // lamp falloff across the frame, share of the brightness
  double contrast = 1.0;       // texture contrast kept
};

// The current frame: `world` turned by `rotation_rad` about `centre` and moved by `shift`
// (content at centre is seen at centre + shift), cut at `frame`.
cv::Mat moved(const cv::Mat& world, const cv::Point2d& centre, const cv::Point2d& shift, double rotation_rad) {
  const double c = std::cos(rotation_rad);
  const double s = std::sin(rotation_rad);
  // x' = R (x - centre) + centre + shift
  const cv::Matx23d forward(c, -s, centre.x + shift.x - c * centre.x + s * centre.y, s, c,
                            centre.y + shift.y - s * centre.x - c * centre.y);
  cv::Mat out;
  cv::warpAffine(world, out, forward, world.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  return out;
}

cv::Mat troubled(const cv::Mat& grey, const Trouble& t, cv::RNG& rng) {
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  if (t.contrast != 1.0) f = (f - 128.0) * t.contrast + 128.0;
  if (t.blur_sigma_px > 0.0) cv::GaussianBlur(f, f, cv::Size(), t.blur_sigma_px);
  if (t.gradient > 0.0) {
    for (int v = 0; v < f.rows; ++v) {
      float* row = f.ptr<float>(v);
      for (int u = 0; u < f.cols; ++u) {
        const double fall = 1.0 - t.gradient * (0.6 * u / f.cols + 0.4 * v / f.rows);
        row[u] = static_cast<float>(row[u] * fall);
      }
    }
  }
  if (t.noise_dn > 0.0) {
    cv::Mat noise(f.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, t.noise_dn);
    f += noise;
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  if (t.jpeg_quality > 0) {
    std::vector<uchar> bytes;
    cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, t.jpeg_quality});
    out = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
  return out;
}

struct Pair {
  cv::Mat previous;
  cv::Mat current;
  double du_px = 0.0;
  double dv_px = 0.0;
  std::string kind;
};

// Pairs of textured floors, each with its own motion and one or two troubles.
std::vector<Pair> texturedPairs(int count, std::uint64_t seed) {
  std::vector<Pair> pairs;
  cv::RNG rng(seed);
  const std::vector<Trouble> troubles = {
      {3.0, 0.0, 0, 0.0, 1.0},   {8.0, 0.0, 0, 0.0, 1.0},  {3.0, 1.5, 0, 0.0, 1.0},
      {3.0, 0.0, 60, 0.0, 1.0},  {3.0, 0.0, 0, 0.5, 1.0},  {4.0, 0.0, 0, 0.0, 0.25},
      {8.0, 1.0, 75, 0.4, 0.5},  {10.0, 0.0, 0, 0.3, 0.3}, {5.0, 2.0, 50, 0.0, 0.6}};
  const char* names[] = {"noise 3",       "noise 8",        "blur 1.5",     "jpeg 60",         "lamp 0.5",
                         "contrast 0.25", "all moderate",   "noisy low contrast", "blur+jpeg"};
  for (int k = 0; k < count; ++k) {
    const cv::Mat world = floorTexture({kWidth + 400, kHeight + 300}, seed * 1000 + static_cast<std::uint64_t>(k));
    const cv::Rect frame(200, 150, kWidth, kHeight);
    const cv::Point2d centre(frame.x + 0.5 * (kWidth - 1), frame.y + 0.5 * (kHeight - 1));
    const cv::Point2d shift(rng.uniform(-0.15, 0.15) * kWidth, rng.uniform(-0.15, 0.15) * kHeight);
    const double rotation = rng.uniform(-3.0, 3.0) * CV_PI / 180.0;
    const std::size_t t = static_cast<std::size_t>(k) % troubles.size();
    Pair pair;
    pair.previous = troubled(world(frame), troubles[t], rng);
    pair.current = troubled(moved(world, centre, shift, rotation)(frame), troubles[t], rng);
    pair.du_px = shift.x;
    pair.dv_px = shift.y;
    pair.kind = names[t];
    pairs.push_back(pair);
  }
  return pairs;
}

struct Outcome {
  int answered = 0;
  int wrong = 0;  // answered more than 0.5 px off
  double largest_error_px = 0.0;
  std::vector<std::string> refusals;
};

// With `prior_error_px`, each pair is given the true shift off by that much as a prior (the
// pipeline's prediction from the vehicle's motion), within a 0.999 gate of a 1 px sigma.
Outcome run(const std::vector<Pair>& pairs, const VoOptions& options, double prior_error_px = -1.0) {
  Outcome o;
  int k = 0;
  for (const Pair& p : pairs) {
    std::optional<ShiftPrior> prior;
    if (prior_error_px >= 0.0) {
      const double angle = 2.4 * k++;
      prior = ShiftPrior{Eigen::Vector2d(p.du_px + prior_error_px * std::cos(angle),
                                         p.dv_px + prior_error_px * std::sin(angle)),
                         3.72};
    }
    const ShiftEstimate e = estimateShift(prepareFrame(p.previous, options), prepareFrame(p.current, options), options,
                                          std::nullopt, prior);
    if (!e.valid) {
      o.refusals.push_back(p.kind + ": " + e.reason);
      continue;
    }
    ++o.answered;
    const double error = std::hypot(e.du_px - p.du_px, e.dv_px - p.dv_px);
    o.largest_error_px = std::max(o.largest_error_px, error);
    if (error > 0.5) ++o.wrong;
  }
  return o;
}

std::string listed(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += "\n  " + x;
  return s;
}

// Brick floors (a tiled pool floor): the same troubles, motion and turn.
std::vector<Pair> brickPairs(int count, std::uint64_t seed) {
  std::vector<Pair> pairs;
  cv::RNG rng(seed);
  for (int k = 0; k < count; ++k) {
    const cv::Mat world = test::brickTexture({kWidth + 400, kHeight + 300}, {64, 24}, seed * 100 + static_cast<std::uint64_t>(k));
    const cv::Rect frame(200, 150, kWidth, kHeight);
    const cv::Point2d centre(frame.x + 0.5 * (kWidth - 1), frame.y + 0.5 * (kHeight - 1));
    const cv::Point2d shift(rng.uniform(-0.15, 0.15) * kWidth, rng.uniform(-0.15, 0.15) * kHeight);
    const double rotation = rng.uniform(-2.0, 2.0) * CV_PI / 180.0;
    const Trouble trouble{rng.uniform(2.0, 6.0), k % 3 == 0 ? 1.0 : 0.0, k % 4 == 0 ? 70 : 0, k % 2 == 0 ? 0.3 : 0.0,
                          k % 5 == 0 ? 0.5 : 1.0};
    Pair pair;
    pair.previous = troubled(world(frame), trouble, rng);
    pair.current = troubled(moved(world, centre, shift, rotation)(frame), trouble, rng);
    pair.du_px = shift.x;
    pair.dv_px = shift.y;
    pair.kind = "bricks";
    pairs.push_back(pair);
  }
  return pairs;
}

// Floors without texture: a flat grey with sensor noise, a smooth lamp gradient, JPEG.
std::vector<Pair> texturelessPairs(int count, std::uint64_t seed) {
  std::vector<Pair> pairs;
  cv::RNG rng(seed);
  for (int k = 0; k < count; ++k) {
    const cv::Mat flat(kHeight, kWidth, CV_8UC1, cv::Scalar(rng.uniform(60, 200)));
    const Trouble trouble{rng.uniform(1.0, 8.0), 0.0, k % 2 == 0 ? 60 : 0, k % 3 == 0 ? 0.5 : 0.0, 1.0};
    Pair pair;
    pair.previous = troubled(flat, trouble, rng);
    pair.current = troubled(flat, trouble, rng);
    pair.kind = "texture-free";
    pairs.push_back(pair);
  }
  return pairs;
}

TEST(SyntheticPairSet, TexturedPairsAreAnsweredAndRight) {
  const std::vector<Pair> pairs = texturedPairs(27, 16);
  // The method before the frames' noise set the threshold and the alignment could go on.
  VoOptions fixed;
  fixed.noise_score_margin = 0.0;
  fixed.min_score_floor = fixed.min_score;
  fixed.refine_continuations = 0;
  const Outcome before = run(pairs, fixed);
  const Outcome o = run(pairs, VoOptions{});
  std::printf("textured, fixed 0.88 and 12 iterations: %d of %zu answered, %d wrong, largest error %.3f px\n",
              before.answered, pairs.size(), before.wrong, before.largest_error_px);
  std::printf("textured: %d of %zu answered, %d wrong, largest error %.3f px%s\n", o.answered, pairs.size(), o.wrong,
              o.largest_error_px, listed(o.refusals).c_str());
  // Measured: 11 of 27 before, 19 of 27 now, none wrong, the largest error 0.051 px. The
  // refusals left: alignments that do not settle (noise 8 DN, the lamp) and blurred JPEG pairs
  // whose correlation the measured noise does not explain.
  EXPECT_EQ(before.wrong, 0);
  EXPECT_EQ(o.wrong, 0);
  EXPECT_GE(o.answered, 19);
  EXPECT_GT(o.answered, before.answered + 5);
  EXPECT_LE(o.largest_error_px, 0.1);
}

TEST(SyntheticPairSet, BrickPairsWithAPriorAreAnsweredAndRight) {
  const std::vector<Pair> pairs = brickPairs(12, 17);
  const Outcome alone = run(pairs, VoOptions{});
  const Outcome with_prior = run(pairs, VoOptions{}, 1.5);
  std::printf("bricks: alone %d of %zu answered, %d wrong; with a prior 1.5 px off %d answered, %d wrong, largest "
              "error %.3f px%s\n",
              alone.answered, pairs.size(), alone.wrong, with_prior.answered, with_prior.wrong,
              with_prior.largest_error_px, listed(with_prior.refusals).c_str());
  EXPECT_EQ(alone.wrong, 0);
  EXPECT_EQ(with_prior.wrong, 0);
  // Measured: 10 of 12 with the prior (none alone); the two refused find no alignment within
  // the gate after a turn of up to 2 degrees.
  EXPECT_GE(with_prior.answered, 10);
  EXPECT_LE(with_prior.largest_error_px, 0.1);
}

TEST(SyntheticPairSet, TexturelessPairsAreRefused) {
  const std::vector<Pair> pairs = texturelessPairs(8, 18);
  const Outcome o = run(pairs, VoOptions{});
  std::printf("texture-free: %d of %zu answered%s\n", o.answered, pairs.size(), listed(o.refusals).c_str());
  EXPECT_EQ(o.answered, 0);
}

}  // namespace
}  // namespace tankside::core
