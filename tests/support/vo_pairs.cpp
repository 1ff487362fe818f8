#include "vo_pairs.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "tankside/core/model/pose2.h"
#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/sim/floor_texture.h"

namespace tankside::test {

namespace {

constexpr double kPi = 3.14159265358979323846;

double uniform(std::mt19937_64& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}

// dst(x) = photo(centre_photo + R(angle) (x - centre_frame) + offset), bicubic.
cv::Mat cut(const cv::Mat& photo, cv::Size size, double angle_rad, const cv::Point2d& offset) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  const cv::Point2d frame_centre(0.5 * (size.width - 1), 0.5 * (size.height - 1));
  const cv::Point2d photo_centre(0.5 * (photo.cols - 1), 0.5 * (photo.rows - 1));
  const cv::Point2d t =
      photo_centre + offset -
      cv::Point2d(c * frame_centre.x - s * frame_centre.y, s * frame_centre.x + c * frame_centre.y);
  const cv::Matx23d photo_from_frame(c, -s, t.x, s, c, t.y);
  cv::Mat frame;
  cv::warpAffine(photo, frame, photo_from_frame, size, cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REFLECT_101);
  frame.convertTo(frame, CV_32F);
  return frame;
}

cv::Mat hotspot(cv::Size size, const cv::Point2d& centre, double sigma_px, double strength) {
  cv::Mat gain(size, CV_32F);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const double r2 = (u - centre.x) * (u - centre.x) + (v - centre.y) * (v - centre.y);
      gain.at<float>(v, u) =
          static_cast<float>(1.0 + strength * std::exp(-0.5 * r2 / (sigma_px * sigma_px)));
    }
  }
  return gain;
}

cv::Mat finish(cv::Mat frame, double noise_dn, std::mt19937_64& rng) {
  cv::Mat noise(frame.size(), CV_32F);
  cv::RNG cv_rng(rng());
  cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_dn);
  frame += noise;
  cv::Mat out;
  frame.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

}  // namespace

std::vector<ShiftPair> simulatorFloorPairs(int count, std::uint64_t seed,
                                           const PairRanges& ranges) {
  const core::FloorTexture floor(core::FloorTextureOptions::clean(), {0.0, 0.0}, {3.0, 3.0}, seed);
  const core::DownwardCameraOptions options = core::DownwardCameraOptions::clean();
  core::DownwardCameraRenderer renderer(options, floor, seed + 1);
  std::mt19937_64 rng(seed + 2);
  const double s = options.metresPerPixel();
  std::vector<ShiftPair> pairs;
  for (int i = 0; i < count; ++i) {
    const core::Pose2 a(uniform(rng, 0.5, 2.5), uniform(rng, 0.5, 2.5), uniform(rng, -kPi, kPi));
    // Body motion giving an image shift within the ranges: dv = dx / s, du = dy / s.
    const double dx = uniform(rng, -1.0, 1.0) * ranges.max_shift_fraction * options.height_px * s;
    const double dy = uniform(rng, -1.0, 1.0) * ranges.max_shift_fraction * options.width_px * s;
    const double dtheta = uniform(rng, -1.0, 1.0) * ranges.max_rotation_deg * kPi / 180.0;
    const core::Pose2 b = a * core::Pose2(dx, dy, dtheta);
    ShiftPair pair;
    pair.previous = renderer.render(a);
    pair.current = renderer.render(b);
    const core::DownwardShift truth = renderer.trueShift(a, b);
    pair.du_px = truth.du_px;
    pair.dv_px = truth.dv_px;
    pair.dtheta_rad = truth.dtheta_rad;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

std::vector<ShiftPair> photographPairs(const cv::Mat& photo_grey, int count, std::uint64_t seed,
                                       cv::Size size, const PairRanges& ranges) {
  CV_Assert(photo_grey.type() == CV_8UC1);
  std::mt19937_64 rng(seed);
  std::vector<ShiftPair> pairs;
  const cv::Point2d centre(0.5 * (size.width - 1), 0.5 * (size.height - 1));
  for (int i = 0; i < count; ++i) {
    ShiftPair pair;
    pair.du_px = uniform(rng, -1.0, 1.0) * ranges.max_shift_fraction * size.width;
    pair.dv_px = uniform(rng, -1.0, 1.0) * ranges.max_shift_fraction * size.height;
    pair.dtheta_rad = uniform(rng, -1.0, 1.0) * ranges.max_rotation_deg * kPi / 180.0;
    // The previous frame sits at a random sub-pixel place; a floor point p of it is at
    // R(dtheta)(p - c) + c + d in the current frame, so the current frame samples the photo
    // at prev^-1 of R(-dtheta)(x - c - d) + c.
    const cv::Point2d start(uniform(rng, -3.0, 3.0), uniform(rng, -3.0, 3.0));
    const double angle = uniform(rng, -0.2, 0.2);
    cv::Mat previous = cut(photo_grey, size, angle, start);
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    // Current frame pixel x -> previous frame pixel q = R(-dtheta)(x - c - d) + c -> photo.
    const double total = angle - pair.dtheta_rad;
    const double cd = std::cos(-pair.dtheta_rad);
    const double sd = std::sin(-pair.dtheta_rad);
    const cv::Point2d moved(-(cd * pair.du_px - sd * pair.dv_px),
                            -(sd * pair.du_px + cd * pair.dv_px));
    // q(centre) = centre + moved; its photo offset = R(angle) moved + start.
    const cv::Point2d offset(c * moved.x - s * moved.y + start.x,
                             s * moved.x + c * moved.y + start.y);
    cv::Mat current = cut(photo_grey, size, total, offset);

    const double contrast = uniform(rng, 0.6, 1.4);
    const double brightness = uniform(rng, -25.0, 25.0);
    current = current * contrast + brightness;
    if (uniform(rng, 0.0, 1.0) < 0.5) {
      const double sigma = uniform(rng, 0.3, 1.2);
      cv::GaussianBlur(current, current, cv::Size(0, 0), sigma);
    }
    const cv::Point2d lamp(centre.x + uniform(rng, -0.3, 0.3) * size.width,
                           centre.y + uniform(rng, -0.3, 0.3) * size.height);
    const double lamp_sigma = uniform(rng, 0.15, 0.4) * size.width;
    previous = previous.mul(hotspot(size, lamp, lamp_sigma, uniform(rng, 0.0, 0.6)));
    current = current.mul(hotspot(size, lamp, lamp_sigma, uniform(rng, 0.0, 0.6)));
    pair.previous = finish(previous, uniform(rng, 1.0, 4.0), rng);
    pair.current = finish(current, uniform(rng, 1.0, 4.0), rng);
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

cv::Mat brickTexture(cv::Size size, cv::Size brick_px, std::uint64_t seed) {
  cv::Mat wall(size, CV_32F);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> grain(0.0f, 4.0f);
  const int joint = 3;
  for (int v = 0; v < size.height; ++v) {
    const int row = v / brick_px.height;
    const int shift = (row % 2) * brick_px.width / 2;
    for (int u = 0; u < size.width; ++u) {
      const bool mortar = v % brick_px.height < joint || (u + shift) % brick_px.width < joint;
      wall.at<float>(v, u) = (mortar ? 200.0f : 110.0f) + grain(rng);
    }
  }
  cv::GaussianBlur(wall, wall, cv::Size(0, 0), 0.8);
  cv::Mat out;
  wall.convertTo(out, CV_8U);
  return out;
}

cv::Mat grainTexture(cv::Size size, double blur_sigma_px, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat f(size, CV_32F);
  rng.fill(f, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(f, f, cv::Size(), blur_sigma_px);
  cv::normalize(f, f, 40.0, 210.0, cv::NORM_MINMAX);
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

cv::Mat turnedAbout(const cv::Mat& frame, const cv::Point2d& centre, const cv::Point2d& shift,
                    double rotation_rad) {
  const double c = std::cos(rotation_rad);
  const double s = std::sin(rotation_rad);
  // x' = R (x - centre) + centre + shift
  const cv::Matx23d forward(c, -s, centre.x + shift.x - c * centre.x + s * centre.y, s, c,
                            centre.y + shift.y - s * centre.x - c * centre.y);
  cv::Mat out;
  cv::warpAffine(frame, out, forward, frame.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace tankside::test
