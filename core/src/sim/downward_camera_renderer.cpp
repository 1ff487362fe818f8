#include "tankside/core/sim/downward_camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "tankside/core/model/angle.h"
#include "tankside/core/sim/camera_controls.h"

namespace tankside::core {

namespace {

// Concrete under the vehicle's white light, seen through a few decimetres of water: red a
// little weaker than green and blue (B, G, R).
constexpr float kTint[3] = {1.00f, 1.02f, 0.90f};

void requireRange(double value, double low, double high, const char* name) {
  if (!(value >= low && value <= high)) {
    throw std::invalid_argument(std::string("downward camera: ") + name + " " +
                                std::to_string(value) + " is outside [" + std::to_string(low) +
                                ", " + std::to_string(high) + "]");
  }
}

}  // namespace

void DownwardCameraOptions::check() const {
  requireRange(width_px, 8, 8192, "width_px");
  requireRange(height_px, 8, 8192, "height_px");
  requireRange(focal_px, 1.0, 1e5, "focal_px");
  requireRange(rate_hz, 0.1, 1000.0, "rate_hz");
  requireRange(height_above_floor_m, 0.01, 10.0, "height_above_floor_m");
  requireRange(offset_x_m, -5.0, 5.0, "offset_x_m");
  requireRange(offset_y_m, -5.0, 5.0, "offset_y_m");
  requireRange(brightness, 0.0, 4.0, "brightness");
  requireRange(vignetting, 0.0, 0.95, "vignetting");
  requireRange(noise_sigma_dn, 0.0, 50.0, "noise_sigma_dn");
  requireRange(exposure_s, 0.0, 1.0, "exposure_s");
  requireRange(attenuation_per_m, 0.0, 20.0, "attenuation_per_m");
  requireRange(backscatter_dn, 0.0, 255.0, "backscatter_dn");
  requireRange(marine_snow_per_frame, 0.0, 1000.0, "marine_snow_per_frame");
  requireRange(flicker_sigma, 0.0, 0.5, "flicker_sigma");
  requireRange(auto_exposure_time_s, 0.001, 60.0, "auto_exposure_time_s");
}

void DownwardCameraOptions::makeClean() {
  motion_blur = false;
  attenuation_per_m = 0.0;
  backscatter_dn = 0.0;
  marine_snow_per_frame = 0.0;
  flicker_sigma = 0.0;
  auto_exposure = false;
}

DownwardCameraRenderer::DownwardCameraRenderer(const DownwardCameraOptions& options,
                                               const FloorTexture& floor, std::uint64_t seed)
    : options_(options), floor_(floor), random_(deriveSeed(seed, 30)), effects_random_(deriveSeed(seed, 32)) {
  options_.check();
  const cv::Size size(options_.width_px, options_.height_px);
  noise_ = SensorNoise(size, 3, options_.noise_sigma_dn, deriveSeed(seed, 31));
  vignette_.create(size, CV_32FC1);
  const double cx = 0.5 * (size.width - 1);
  const double cy = 0.5 * (size.height - 1);
  const double corner2 = cx * cx + cy * cy;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / corner2;
      vignette_.at<float>(v, u) = static_cast<float>(options_.brightness * (1.0 - options_.vignetting * r2));
    }
  }
}

double DownwardCameraRenderer::metresPerPixel(const DownwardView& view) const {
  return (options_.height_above_floor_m + view.altitude_offset_m) / options_.focal_px;
}

Eigen::Vector2d DownwardCameraRenderer::centreOnFloor(const DownwardView& view) const {
  const double height = options_.height_above_floor_m + view.altitude_offset_m;
  return {options_.offset_x_m - height * std::tan(view.pitch_rad), options_.offset_y_m + height * std::tan(view.roll_rad)};
}

Eigen::Vector2d DownwardCameraRenderer::pixelOf(const Pose2& world_from_body, const Eigen::Vector2d& world_m,
                                                const DownwardView& view) const {
  const Eigen::Vector2d body = world_from_body.transformTo(world_m);
  const double scale = metresPerPixel(view);
  const Eigen::Vector2d centre = centreOnFloor(view);
  return {0.5 * (options_.width_px - 1) - (body.y() - centre.y()) / scale,
          0.5 * (options_.height_px - 1) - (body.x() - centre.x()) / scale};
}

DownwardShift DownwardCameraRenderer::trueShift(const Pose2& previous, const Pose2& current,
                                                const DownwardView& previous_view,
                                                const DownwardView& current_view) const {
  const Eigen::Vector2d centre(0.5 * (options_.width_px - 1), 0.5 * (options_.height_px - 1));
  const Eigen::Vector2d under_centre = previous.transformFrom(centreOnFloor(previous_view));
  const Eigen::Vector2d seen = pixelOf(current, under_centre, current_view);
  return {seen.x() - centre.x(), seen.y() - centre.y(), wrapAngle(current.theta() - previous.theta())};
}

void DownwardCameraRenderer::addMarineSnow(cv::Mat& grey) {
  // Particles a few centimetres from the lens: lit brightly by the lamp beside it, far out of
  // focus, and gone by the next frame (they cross the view in a fraction of a second).
  const double mean = options_.marine_snow_per_frame;
  // Poisson count by inversion (the mean is small).
  int count = 0;
  for (double p = std::exp(-mean), cdf = p, u = effects_random_.uniform(); u > cdf && count < 10000;) {
    ++count;
    p *= mean / count;
    cdf += p;
  }
  if (count == 0) return;
  cv::Mat snow = cv::Mat::zeros(grey.size(), CV_8UC1);
  for (int i = 0; i < count; ++i) {
    const cv::Point centre(static_cast<int>(effects_random_.below(static_cast<std::uint64_t>(grey.cols))),
                           static_cast<int>(effects_random_.below(static_cast<std::uint64_t>(grey.rows))));
    cv::circle(snow, centre, static_cast<int>(effects_random_.uniform(1.5, 6.0)),
               cv::Scalar(effects_random_.uniform(40.0, 140.0)), cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(snow, snow, cv::Size(0, 0), 1.5);
  cv::add(grey, snow, grey);
}

cv::Mat DownwardCameraRenderer::render(const Pose2& world_from_body,
                                       const Eigen::Vector2d& body_velocity_mps, const DownwardView& view) {
  // Image pixel (u, v) -> body point -> world point -> floor texel is affine; warpAffine
  // with the inverse flag takes exactly that destination-to-source map.
  const double scale = metresPerPixel(view);
  const Eigen::Vector2d centre_m = centreOnFloor(view);
  const double cx = 0.5 * (options_.width_px - 1);
  const double cy = 0.5 * (options_.height_px - 1);
  const Eigen::Matrix2d rotation = world_from_body.rotation();
  // body = offset + A * (u, v) + b with A = [[0, -s], [-s, 0]], b = s * (cy, cx).
  Eigen::Matrix2d a;
  a << 0.0, -scale, -scale, 0.0;
  const Eigen::Vector2d b(centre_m.x() + scale * cy, centre_m.y() + scale * cx);
  const double inv_texel = 1.0 / floor_.texelM();
  const Eigen::Matrix2d m = inv_texel * rotation * a;
  const Eigen::Vector2d t =
      inv_texel * (rotation * b + world_from_body.translation() - floor_.originM());
  const cv::Matx23d texel_from_pixel(m(0, 0), m(0, 1), t.x(), m(1, 0), m(1, 1), t.y());
  cv::Mat grey;
  cv::warpAffine(floor_.image(), grey, texel_from_pixel, cv::Size(options_.width_px, options_.height_px),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT_101);

  if (options_.motion_blur && options_.exposure_s > 0.0) {
    // The floor's image velocity at the centre, from the body velocity.
    const Eigen::Vector2d image_velocity(body_velocity_mps.y() / scale, body_velocity_mps.x() / scale);
    const Eigen::Vector2d streak = image_velocity * options_.exposure_s;
    const int length = static_cast<int>(std::lround(streak.norm()));
    if (length >= 2) {
      cv::Mat kernel = cv::Mat::zeros(2 * length + 1, 2 * length + 1, CV_32FC1);
      const Eigen::Vector2d step = streak / length;
      for (int i = 0; i <= length; ++i) {
        const Eigen::Vector2d p = step * (i - 0.5 * length);
        kernel.at<float>(static_cast<int>(std::lround(length + p.y())),
                         static_cast<int>(std::lround(length + p.x()))) += 1.0f;
      }
      kernel /= cv::sum(kernel)[0];
      cv::filter2D(grey, grey, -1, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT_101);
    }
  }

  if (options_.marine_snow_per_frame > 0.0) addMarineSnow(grey);

  // The light's path lamp -> floor -> camera is twice the height: the floor is dimmed by the
  // water, which adds its own backscatter in proportion to what it takes away.
  const double height_m = options_.height_above_floor_m + view.altitude_offset_m;
  const double transmission = std::exp(-options_.attenuation_per_m * 2.0 * height_m);
  const double veil_dn = options_.backscatter_dn * (1.0 - transmission);
  double frame_gain = transmission;
  if (options_.flicker_sigma > 0.0) frame_gain *= std::max(0.0, 1.0 + options_.flicker_sigma * effects_random_.gaussian());
  if (options_.auto_exposure) {
    // The camera sets this frame's gain from what it measured on the previous ones.
    const double measured = frame_gain * (cv::mean(grey)[0] + veil_dn / transmission);
    if (target_mean_dn_ < 0.0) target_mean_dn_ = measured;
    const double applied = exposure_gain_;
    const double step = 1.0 - std::exp(-1.0 / (options_.rate_hz * options_.auto_exposure_time_s));
    exposure_gain_ *= std::pow(target_mean_dn_ / std::max(measured * exposure_gain_, 1.0), step);
    exposure_gain_ = std::clamp(exposure_gain_, 0.25, 4.0);
    frame_gain *= applied;
  }
  frame_gain *= exposure_;
  // The veil is the lamp's light too: it flickers and is exposed with the floor.
  const float offset = static_cast<float>(veil_dn * frame_gain / transmission);

  cv::Mat image(grey.size(), CV_8UC3);
  if (frame_gain == 1.0 && offset == 0.0f) {
    for (int v = 0; v < image.rows; ++v) {
      const auto* g = grey.ptr<std::uint8_t>(v);
      const auto* gain = vignette_.ptr<float>(v);
      auto* out = image.ptr<std::uint8_t>(v);
      for (int u = 0; u < image.cols; ++u) {
        const float value = g[u] * gain[u];
        for (int ch = 0; ch < 3; ++ch) {
          out[3 * u + ch] = static_cast<std::uint8_t>(std::min(255.0f, value * kTint[ch] + 0.5f));
        }
      }
    }
  } else {
    const float k = static_cast<float>(frame_gain);
    for (int v = 0; v < image.rows; ++v) {
      const auto* g = grey.ptr<std::uint8_t>(v);
      const auto* gain = vignette_.ptr<float>(v);
      auto* out = image.ptr<std::uint8_t>(v);
      for (int u = 0; u < image.cols; ++u) {
        const float value = (g[u] * k + offset) * gain[u];
        for (int ch = 0; ch < 3; ++ch) {
          out[3 * u + ch] = static_cast<std::uint8_t>(std::clamp(value * kTint[ch] + 0.5f, 0.0f, 255.0f));
        }
      }
    }
  }
  noise_.apply(image, random_);
  return image;
}

void DownwardCameraRenderer::setExposure(double relative) {
  CameraControls check;
  check.downward_exposure = relative;
  check.check();
  exposure_ = relative;
}

}  // namespace tankside::core
