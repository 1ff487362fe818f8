// The visual odometry on a set of synthetic textured pairs with known motion and the imaging
// troubles a real downward camera has: sensor noise, blur, JPEG, an uneven lamp, low contrast,
// motion up to 15 % of the frame with a few degrees of turn; a periodic brick floor; a floor
// without texture. A second, broader set draws every trouble at random for each frame on its
// own (JPEG quality 60-90, blur up to 1.5 px sigma, texture down to 10 grey levels, vignetting)
// over floors of several kinds (grain at several scales, sand and gravel, concrete with pores
// and stains, woven fabric), with tiles and bricks as the periodic floors. Every pair is made
// from fixed seeds, so the rates asserted here are exact figures of these sets (printed by the
// test), not estimates.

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
  return test::turnedAbout(world, centre, shift, rotation_rad);
}

// A float frame with sensor noise of `noise_dn` (none at 0), as 8 bits, through JPEG at
// `jpeg_quality` (none at 0).
cv::Mat noisyEightBit(cv::Mat f, double noise_dn, int jpeg_quality, cv::RNG& rng) {
  if (noise_dn > 0.0) {
    cv::Mat noise(f.size(), CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_dn);
    f += noise;
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  if (jpeg_quality > 0) {
    std::vector<uchar> bytes;
    cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
    out = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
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
  return noisyEightBit(f, t.noise_dn, t.jpeg_quality, rng);
}

// Sand and gravel: grains of random size and brightness dropped on a grainy ground.
cv::Mat gravelTexture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat f(size, CV_32F);
  rng.fill(f, cv::RNG::NORMAL, 128.0, 6.0);
  const int grains = size.area() / 60;
  for (int k = 0; k < grains; ++k) {
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Size axes(rng.uniform(1, 6), rng.uniform(1, 6));
    cv::ellipse(f, centre, axes, rng.uniform(0.0, 180.0), 0.0, 360.0, cv::Scalar(rng.uniform(70.0, 190.0)), -1,
                cv::LINE_AA);
  }
  cv::GaussianBlur(f, f, cv::Size(), 0.7);
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

// Concrete: fine grain, dark pores and broad stains.
cv::Mat concreteTexture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat grain(size, CV_32F);
  rng.fill(grain, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(grain, grain, cv::Size(), 1.2);
  cv::Mat stains(size, CV_32F);
  rng.fill(stains, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(stains, stains, cv::Size(), 25.0);
  cv::normalize(stains, stains, -20.0, 20.0, cv::NORM_MINMAX);
  cv::Mat f = 140.0 + grain * 25.0 + stains;
  const int pores = size.area() / 900;
  for (int k = 0; k < pores; ++k) {
    cv::circle(f, {rng.uniform(0, size.width), rng.uniform(0, size.height)}, rng.uniform(1, 4),
               cv::Scalar(rng.uniform(40.0, 90.0)), -1, cv::LINE_AA);
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

// Woven fabric: threads of uneven width and shade in two directions, over and under.
cv::Mat fabricTexture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  const auto threads = [&](int length) {
    std::vector<float> shade(static_cast<std::size_t>(length));
    int at = 0;
    while (at < length) {
      const int width = rng.uniform(3, 8);
      const float value = static_cast<float>(rng.uniform(-30.0, 30.0));
      for (int k = 0; k < width && at < length; ++k, ++at) shade[static_cast<std::size_t>(at)] = value;
    }
    return shade;
  };
  const std::vector<float> warp = threads(size.width);
  const std::vector<float> weft = threads(size.height);
  cv::Mat f(size, CV_32F);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const bool over = ((u / 5) + (v / 5)) % 2 == 0;
      f.at<float>(v, u) = 128.0f + (over ? warp[static_cast<std::size_t>(u)] : weft[static_cast<std::size_t>(v)]);
    }
  }
  cv::Mat fibre(size, CV_32F);
  rng.fill(fibre, cv::RNG::NORMAL, 0.0, 8.0);
  f += fibre;
  cv::GaussianBlur(f, f, cv::Size(), 0.8);
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

// Square tiles with grout (a pool floor): 15 cm tiles at `tile_px`, a little mottling.
cv::Mat tileTexture(cv::Size size, int tile_px, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat f(size, CV_32F);
  rng.fill(f, cv::RNG::NORMAL, 0.0, 3.0);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const bool grout = v % tile_px < 4 || u % tile_px < 4;
      f.at<float>(v, u) += grout ? 80.0f : 170.0f;
    }
  }
  cv::GaussianBlur(f, f, cv::Size(), 0.9);
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

// One frame's troubles drawn at random: sensor noise, blur, JPEG, a lamp and vignetting, and
// the texture's contrast brought down to as little as 10 grey levels (its standard deviation).
struct FrameTrouble {
  double noise_dn = 2.0;
  double blur_sigma_px = 0.0;
  int jpeg_quality = 0;
  double vignetting = 0.0;  // brightness lost at the corners
  cv::Point2d lamp{0.5, 0.5};
  double lamp_gain = 0.0;
};

FrameTrouble drawTrouble(cv::RNG& rng) {
  FrameTrouble t;
  t.noise_dn = rng.uniform(1.0, 6.0);
  t.blur_sigma_px = rng.uniform(0.0, 1.0) < 0.6 ? rng.uniform(0.0, 1.5) : 0.0;
  t.jpeg_quality = rng.uniform(0.0, 1.0) < 0.6 ? rng.uniform(60, 91) : 0;
  t.vignetting = rng.uniform(0.0, 0.5);
  t.lamp = {rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8)};
  t.lamp_gain = rng.uniform(0.0, 0.5);
  return t;
}

// `grey` with its texture scaled to `contrast_dn` standard deviation about its mean, then
// the frame's troubles.
cv::Mat imaged(const cv::Mat& grey, double contrast_dn, const FrameTrouble& t, cv::RNG& rng) {
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  cv::Scalar mean;
  cv::Scalar deviation;
  cv::meanStdDev(f, mean, deviation);
  f = (f - mean[0]) * (contrast_dn / std::max(1e-6, deviation[0])) + 120.0;
  if (t.blur_sigma_px > 0.05) cv::GaussianBlur(f, f, cv::Size(), t.blur_sigma_px);
  const double half_diagonal = 0.5 * std::hypot(f.cols, f.rows);
  for (int v = 0; v < f.rows; ++v) {
    float* row = f.ptr<float>(v);
    for (int u = 0; u < f.cols; ++u) {
      const double r = std::hypot(u - 0.5 * f.cols, v - 0.5 * f.rows) / half_diagonal;
      const double lu = u - t.lamp.x * f.cols;
      const double lv = v - t.lamp.y * f.rows;
      const double lamp = 1.0 + t.lamp_gain * std::exp(-(lu * lu + lv * lv) / (2.0 * 150.0 * 150.0));
      row[u] = static_cast<float>(row[u] * (1.0 - t.vignetting * r * r) * lamp);
    }
  }
  return noisyEightBit(f, t.noise_dn, t.jpeg_quality, rng);
}

struct Pair {
  cv::Mat previous;
  cv::Mat current;
  double du_px = 0.0;
  double dv_px = 0.0;
  double rotation_rad = 0.0;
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
    pair.rotation_rad = rotation;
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
      char truth[120];
      std::snprintf(truth, sizeof truth, " (truth %.1f, %.1f, %.2f deg)", p.du_px, p.dv_px, p.rotation_rad * 180.0 / CV_PI);
      o.refusals.push_back(p.kind + ": " + e.reason + truth);
      continue;
    }
    ++o.answered;
    const double error = std::hypot(e.du_px - p.du_px, e.dv_px - p.dv_px);
    o.largest_error_px = std::max(o.largest_error_px, error);
    if (error > 0.5) {
      ++o.wrong;
      char line[200];
      std::snprintf(line, sizeof line, "%s: WRONG by %.2f px (truth %.2f, %.2f, %.2f deg), correlation %.3f, peak ratio %.3f",
                    p.kind.c_str(), error, p.du_px, p.dv_px, p.rotation_rad * 180.0 / CV_PI, e.score, e.peak_ratio);
      o.refusals.push_back(line);
    }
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
    pair.rotation_rad = rotation;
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

enum class Floor { kGrain, kGravel, kConcrete, kFabric, kTiles, kBricks, kFlat };

const char* floorName(Floor floor) {
  switch (floor) {
    case Floor::kGrain: return "grain";
    case Floor::kGravel: return "gravel";
    case Floor::kConcrete: return "concrete";
    case Floor::kFabric: return "fabric";
    case Floor::kTiles: return "tiles";
    case Floor::kBricks: return "bricks";
    case Floor::kFlat: return "texture-free";
  }
  return "?";
}

cv::Mat floorOf(Floor floor, cv::Size size, std::uint64_t seed) {
  switch (floor) {
    case Floor::kGrain: return floorTexture(size, seed);
    case Floor::kGravel: return gravelTexture(size, seed);
    case Floor::kConcrete: return concreteTexture(size, seed);
    case Floor::kFabric: return fabricTexture(size, seed);
    case Floor::kTiles: return tileTexture(size, 96, seed);
    case Floor::kBricks: return test::brickTexture(size, {64, 24}, seed);
    case Floor::kFlat: break;
  }
  return cv::Mat(size, CV_8UC1, cv::Scalar(128));
}

// `count` pairs of each floor: motion up to 15 % of the frame and 4 degrees of turn, each
// frame with troubles of its own, the texture at 10 to 40 grey levels (standard deviation).
std::vector<Pair> broadPairs(const std::vector<Floor>& floors, int count, std::uint64_t seed) {
  std::vector<Pair> pairs;
  cv::RNG rng(seed);
  const cv::Rect frame(200, 150, kWidth, kHeight);
  const cv::Point2d centre(frame.x + 0.5 * (kWidth - 1), frame.y + 0.5 * (kHeight - 1));
  for (const Floor floor : floors) {
    for (int k = 0; k < count; ++k) {
      const cv::Mat world = floorOf(floor, {kWidth + 400, kHeight + 300}, seed * 1000 + pairs.size());
      const bool flat = floor == Floor::kFlat;
      const cv::Point2d shift = flat ? cv::Point2d()
                                     : cv::Point2d(rng.uniform(-0.15, 0.15) * kWidth, rng.uniform(-0.15, 0.15) * kHeight);
      const double rotation = flat ? 0.0 : rng.uniform(-4.0, 4.0) * CV_PI / 180.0;
      const double contrast_dn = flat ? 0.0 : 10.0 * std::pow(4.0, rng.uniform(0.0, 1.0));
      Pair pair;
      pair.previous = imaged(world(frame), contrast_dn, drawTrouble(rng), rng);
      pair.current = imaged(moved(world, centre, shift, rotation)(frame), contrast_dn, drawTrouble(rng), rng);
      pair.du_px = shift.x;
      pair.dv_px = shift.y;
      pair.rotation_rad = rotation;
      pair.kind = floorName(floor);
      pairs.push_back(pair);
    }
  }
  return pairs;
}

// The method as it was before the turn was looked for, a settled alignment accepted and the
// correlation judged against unmatched floor: every alignment started at no turn, a fixed
// step to converge, the noise-explained threshold alone (down to 0.5).
VoOptions formerOptions() {
  VoOptions former;
  former.max_rotation_deg = 0.0;
  former.settled_fraction = 0.0;
  former.significance_sigmas = 0.0;
  former.min_score_floor = 0.5;
  return former;
}

TEST(SyntheticPairSet, BroadTexturedPairsAreAnsweredAndRight) {
  const std::vector<Pair> pairs = broadPairs({Floor::kGrain, Floor::kGravel, Floor::kConcrete, Floor::kFabric}, 10, 21);
  const Outcome former = run(pairs, formerOptions());
  const Outcome o = run(pairs, VoOptions{});
  std::printf("broad textured, former method: %d of %zu answered, %d wrong, largest error %.3f px\n", former.answered,
              pairs.size(), former.wrong, former.largest_error_px);
  std::printf("broad textured: %d of %zu answered, %d wrong, largest error %.3f px%s\n", o.answered, pairs.size(),
              o.wrong, o.largest_error_px, listed(o.refusals).c_str());
  EXPECT_EQ(former.wrong, 0);
  EXPECT_EQ(o.wrong, 0);
  // Measured: 38 of 40 (30 by the former method), none wrong, the largest error 0.045 px. The
  // two refused are turned 2.7 and 3.6 degrees: one whose resampled surface has a second peak
  // above 0.8 of the first, one whose starts all miss. At least 95 % answered.
  EXPECT_GE(20 * o.answered, 19 * static_cast<int>(pairs.size()));
  EXPECT_GT(o.answered, former.answered + 4);
  EXPECT_LE(o.largest_error_px, 0.1);
}

TEST(SyntheticPairSet, PeriodicFloorsWithAPriorTwoPixelsOffAreTracked) {
  const std::vector<Pair> pairs = broadPairs({Floor::kTiles, Floor::kBricks}, 8, 22);
  const Outcome alone = run(pairs, VoOptions{});
  const Outcome former = run(pairs, formerOptions(), 2.0);
  const Outcome o = run(pairs, VoOptions{}, 2.0);
  std::printf("tiles and bricks: alone %d of %zu answered, %d wrong; former method with a prior 2 px off %d answered, "
              "%d wrong; with a prior 2 px off %d answered, %d wrong, largest error %.3f px%s\n",
              alone.answered, pairs.size(), alone.wrong, former.answered, former.wrong, o.answered, o.wrong,
              o.largest_error_px, listed(o.refusals).c_str());
  EXPECT_EQ(alone.wrong, 0);
  EXPECT_EQ(former.wrong, 0);
  EXPECT_EQ(o.wrong, 0);
  // Measured: 15 of 16 (7 by the former method), none wrong, the largest error 0.43 px (a tile
  // pair: grout lines carry little texture). The one refused, tiles turned 3.4 degrees, finds
  // no alignment within the gate. At least 90 % answered and right.
  EXPECT_GE(10 * o.answered, 9 * static_cast<int>(pairs.size()));
  EXPECT_LE(o.largest_error_px, 0.5);
}

TEST(SyntheticPairSet, BroadTexturelessPairsAreRefusedWithoutTheTextureThreshold) {
  const std::vector<Pair> pairs = broadPairs({Floor::kFlat}, 10, 23);
  const Outcome o = run(pairs, VoOptions{});
  // With no least texture, what refuses them is the correlation against unmatched floor, the
  // noise and the alignment's uncertainty.
  VoOptions no_texture_threshold;
  no_texture_threshold.min_texture_dn = 0.0;
  const Outcome without = run(pairs, no_texture_threshold);
  std::printf("texture-free (broad): %d of %zu answered; without the texture threshold %d answered%s\n", o.answered,
              pairs.size(), without.answered, listed(without.refusals).c_str());
  EXPECT_EQ(o.answered, 0);
  EXPECT_EQ(without.answered, 0);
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
  // Measured: 15 of 27 with the fixed threshold and 12 iterations, 27 of 27 now (19 before the
  // turn was looked for, a settled alignment accepted, JPEG's rounding counted as noise and the
  // correlation judged against unmatched floor), none wrong, the largest error 0.063 px.
  EXPECT_EQ(before.wrong, 0);
  EXPECT_EQ(o.wrong, 0);
  EXPECT_EQ(o.answered, 27);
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
  // Measured: 12 of 12 with the prior (none alone; 10 before the prior's start looked for the
  // turn).
  EXPECT_EQ(with_prior.answered, 12);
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
