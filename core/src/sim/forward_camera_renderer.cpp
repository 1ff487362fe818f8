#include "tankside/core/sim/forward_camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "tankside/core/camera/normalised_coordinate_map.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/sim/camera_controls.h"
#include "tankside/core/sim/procedural_texture.h"

namespace tankside::core {

namespace {

constexpr double kWallTexelM = 0.004;
constexpr int kWallTextureRows = 512;    // 2.05 m of wall height
constexpr int kWallTextureCols = 2048;   // 8.19 m of arc length, then it repeats
constexpr double kMaxViewM = 60.0;
constexpr int kTransmissionCm = 4000;
// Mid-grey albedo of the texture, so that peak_dn_at_1m means "on an average wall".
constexpr float kMeanAlbedo = 140.0f;
constexpr float kFloorAlbedo = 150.0f;
// The water's colour: backscattered ambient light, blue-green (B, G, R).
constexpr float kBackscatter[3] = {0.55f, 0.62f, 0.22f};
constexpr float kWallTint[3] = {0.85f, 0.95f, 0.90f};
constexpr float kSurfaceTint[3] = {1.05f, 1.15f, 0.80f};
// Green paint or algae on a wall: bright in green, dark in blue and red, like the lasers.
constexpr float kGreenPaintTint[3] = {0.30f, 1.45f, 0.20f};
// How much green laser light the blue and red pixels pick up, and how much of the light
// beyond a saturated green pixel bleeds into them (which makes the core of a close line white).
constexpr float kLaserCrosstalk[3] = {0.25f, 1.0f, 0.08f};
constexpr float kSaturationBleed[3] = {0.55f, 0.0f, 0.45f};

void requireRange(double value, double low, double high, const char* name) {
  if (!(value >= low && value <= high)) {
    throw std::invalid_argument(std::string("forward camera: ") + name + " " +
                                std::to_string(value) + " is outside [" + std::to_string(low) +
                                ", " + std::to_string(high) + "]");
  }
}

inline std::uint8_t toByte(float v) {
  return static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
}

// Green marks on the walls, the kind a tank collects (tape, pipes, algae, painted markings):
// blobs of 5-30 cm and thin stripes of 1-3 cm across, some of them horizontal like a laser
// line. The same pattern for the same seed.
cv::Mat greenPaint(cv::Size size, int count, std::uint64_t seed) {
  cv::Mat paint = cv::Mat::zeros(size, CV_8UC1);
  SimRandom random(seed);
  const double texels_per_m = 1.0 / kWallTexelM;
  for (int i = 0; i < count; ++i) {
    const cv::Point centre(static_cast<int>(random.below(static_cast<std::uint64_t>(size.width))),
                           static_cast<int>(random.below(static_cast<std::uint64_t>(size.height))));
    if (random.bernoulli(0.5)) {
      const double radius_m = random.uniform(0.025, 0.15);
      const cv::Size axes(static_cast<int>(radius_m * texels_per_m),
                          static_cast<int>(radius_m * random.uniform(0.4, 1.0) * texels_per_m));
      cv::ellipse(paint, centre, axes, random.uniform(0.0, 180.0), 0.0, 360.0, cv::Scalar(255),
                  cv::FILLED, cv::LINE_AA);
    } else {
      const double length_m = random.uniform(0.2, 1.2);
      const double tilt_rad = random.bernoulli(0.5) ? 0.0 : random.uniform(-0.4, 0.4);
      const cv::Point2d half(0.5 * length_m * texels_per_m * std::cos(tilt_rad),
                             0.5 * length_m * texels_per_m * std::sin(tilt_rad));
      const int thickness = std::max(1, static_cast<int>(random.uniform(0.01, 0.03) * texels_per_m));
      cv::line(paint, cv::Point2d(centre) - half, cv::Point2d(centre) + half, cv::Scalar(255),
               thickness, cv::LINE_AA);
    }
  }
  return paint;
}

}  // namespace

void LaserOptions::check() const {
  requireRange(baseline_m, 0.005, 2.0, "laser baseline_m");
  requireRange(centre_offset_m, -1.0, 1.0, "laser centre_offset_m");
  requireRange(fan_angle_rad, 0.01, kPi, "laser fan_angle_rad");
  requireRange(peak_dn_at_1m, 0.0, 1e5, "laser peak_dn_at_1m");
  requireRange(min_sigma_px, 0.2, 20.0, "laser min_sigma_px");
  requireRange(widening_px_per_m, 0.0, 20.0, "laser widening_px_per_m");
  requireRange(max_range_m, 0.05, 100.0, "laser max_range_m");
  requireRange(lower_power_ratio, 0.0, 10.0, "laser lower_power_ratio");
  for (const auto& [value, name] : {std::pair{upper_pitch_rad, "laser upper_pitch_rad"},
                                    std::pair{lower_pitch_rad, "laser lower_pitch_rad"},
                                    std::pair{upper_roll_rad, "laser upper_roll_rad"},
                                    std::pair{lower_roll_rad, "laser lower_roll_rad"}}) {
    requireRange(value, -0.2, 0.2, name);
  }
}

void LaserOptions::makeClean() {
  upper_pitch_rad = 0.0;
  lower_pitch_rad = 0.0;
  upper_roll_rad = 0.0;
  lower_roll_rad = 0.0;
}

void ForwardCameraOptions::check() const {
  intrinsics.check();
  distortion.check();
  laser.check();
  requireRange(rate_hz, 0.1, 1000.0, "rate_hz");
  requireRange(offset_x_m, -5.0, 5.0, "offset_x_m");
  requireRange(offset_y_m, -5.0, 5.0, "offset_y_m");
  requireRange(yaw_offset_rad, -kPi, kPi, "yaw_offset_rad");
  requireRange(height_above_floor_m, 0.0, 10.0, "height_above_floor_m");
  requireRange(water_depth_m, 0.01, 20.0, "water_depth_m");
  if (height_above_floor_m >= water_depth_m) {
    throw std::invalid_argument("forward camera: sim.forward.height_above_floor_m must be below sim.water.depth_m");
  }
  requireRange(attenuation_per_m, 0.0, 20.0, "attenuation_per_m");
  requireRange(ambient_dn, 0.0, 255.0, "ambient_dn");
  requireRange(noise_sigma_dn, 0.0, 50.0, "noise_sigma_dn");
  requireRange(glint_rate_hz, 0.0, 1000.0, "glint_rate_hz");
  requireRange(wall_contrast, 0.0, 2.0, "wall_contrast");
  requireRange(backscatter, 0.0, 5.0, "backscatter");
  requireRange(surface_brightness, 0.0, 20.0, "surface_brightness");
  requireRange(caustics, 0.0, 5.0, "caustics");
  requireRange(caustics_cell_m, 0.01, 5.0, "caustics_cell_m");
  if (green_distractors < 0 || green_distractors > 1000) {
    throw std::invalid_argument("forward camera: green_distractors " +
                                std::to_string(green_distractors) + " is outside [0, 1000]");
  }
}

ForwardCameraRenderer::ForwardCameraRenderer(const ForwardCameraOptions& options,
                                             const TankGeometry& tank, std::uint64_t seed)
    : options_(options), tank_(tank), random_(deriveSeed(seed, 1)) {
  options_.check();
  camera_ = options_.camera();
  const cv::Size size(options_.intrinsics.width_px, options_.intrinsics.height_px);
  noise_ = SensorNoise(size, 3, options_.noise_sigma_dn, deriveSeed(seed, 2));

  // The grid of normalised x at which rays are cast covers every pixel's x at about half a
  // pixel of spacing, so a per-pixel nearest-column lookup is as good as casting per pixel.
  map_ = normalisedCoordinateMap(camera_, 1);
  double x_min = std::numeric_limits<double>::infinity();
  double x_max = -x_min;
  for (int r = 0; r < map_.rows; ++r) {
    for (int c = 0; c < map_.cols; ++c) {
      x_min = std::min<double>(x_min, map_.at<cv::Vec2f>(r, c)[0]);
      x_max = std::max<double>(x_max, map_.at<cv::Vec2f>(r, c)[0]);
    }
  }
  const int grid_size = 2 * size.width;
  grid_dx_ = (x_max - x_min) / (grid_size - 1);
  grid_x0_ = x_min;
  columns_.resize(grid_size);
  auto gridColumn = [&](float x) {
    const long i = std::lround((x - grid_x0_) / grid_dx_);
    return static_cast<std::uint16_t>(std::clamp(i, 0L, static_cast<long>(grid_size - 1)));
  };
  map_column_.create(map_.size(), CV_16UC1);
  for (int r = 0; r < map_.rows; ++r) {
    for (int c = 0; c < map_.cols; ++c) {
      map_column_.at<std::uint16_t>(r, c) = gridColumn(map_.at<cv::Vec2f>(r, c)[0]);
    }
  }

  // The background is smooth (walls seen through haze), so it is shaded at half resolution
  // and scaled up; the lines, glints and noise are added at full resolution.
  const cv::Mat half_map = normalisedCoordinateMap(camera_, 2);
  half_size_ = half_map.size();
  background_pixels_.reserve(half_map.total());
  for (int r = 0; r < half_map.rows; ++r) {
    for (int c = 0; c < half_map.cols; ++c) {
      const cv::Vec2f n = half_map.at<cv::Vec2f>(r, c);
      background_pixels_.push_back({n[1], std::sqrt(1.0f + n[0] * n[0] + n[1] * n[1]), gridColumn(n[0])});
    }
  }

  // Tank walls: painted concrete with large blotches of uneven light and fine grain.
  const cv::Size wall(kWallTextureCols, kWallTextureRows);
  cv::Mat texture = latticeNoise(wall, 80, 38.0, deriveSeed(seed, 3));
  cv::add(texture, latticeNoise(wall, 12, 14.0, deriveSeed(seed, 4)), texture);
  cv::add(texture, grainNoise(wall, 22.0, deriveSeed(seed, 5)), texture);
  texture.convertTo(wall_texture_, CV_8U, options_.wall_contrast, kMeanAlbedo);
  // The laser's reflectance varies along the line but not within the few millimetres of its
  // own width; smoothing keeps each line profile a clean Gaussian across the rows.
  cv::GaussianBlur(wall_texture_, wall_reflectance_, cv::Size(0, 0), 3.0);
  wall_paint_ = greenPaint(wall, options_.green_distractors, deriveSeed(seed, 6));

  // Per-channel transmission by distance: red is absorbed by the water itself, all channels
  // by the turbidity.
  const double c = options_.attenuation_per_m;
  const double k[3] = {1.15 * c + 0.02, c + 0.05, 1.5 * c + 0.35};
  for (int ch = 0; ch < 3; ++ch) {
    transmission_[ch].resize(kTransmissionCm + 1);
    for (int i = 0; i <= kTransmissionCm; ++i) {
      transmission_[ch][i] = static_cast<float>(std::exp(-k[ch] * i * 0.01));
    }
  }
  line_rows_[0].assign(size.width, -1);
  line_rows_[1].assign(size.width, -1);
}

Pose2 ForwardCameraRenderer::worldFromCamera(const Pose2& world_from_body) const {
  return world_from_body * Pose2(options_.offset_x_m, options_.offset_y_m, options_.yaw_offset_rad);
}

void ForwardCameraRenderer::castColumns(const Pose2& world_from_camera) {
  const Eigen::Vector2d origin = world_from_camera.translation();
  const Eigen::Vector2d forward = world_from_camera.rotation().col(0);
  const Eigen::Vector2d left = world_from_camera.rotation().col(1);
  const LaserOptions& laser = options_.laser;
  const double heights[2] = {laser.centre_offset_m + 0.5 * laser.baseline_m,
                             laser.centre_offset_m - 0.5 * laser.baseline_m};
  const double half_fan_tan = std::tan(0.5 * laser.fan_angle_rad);
  const double tan_pitch[2] = {std::tan(laser.upper_pitch_rad), std::tan(laser.lower_pitch_rad)};
  const double tan_roll[2] = {std::tan(laser.upper_roll_rad), std::tan(laser.lower_roll_rad)};
  const double c = options_.attenuation_per_m + 0.05;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    Column& col = columns_[i];
    const double x = grid_x0_ + static_cast<double>(i) * grid_dx_;
    const double axial = std::sqrt(1.0 + x * x);
    const Eigen::Vector2d direction = (forward - x * left) / axial;  // camera +x is body right
    const auto hit = tank_.castRay(origin, direction, kMaxViewM);
    col.hit = hit.has_value();
    col.laser = false;
    if (!hit) continue;
    col.depth_m = static_cast<float>(hit->distance_m / axial);
    col.s_m = static_cast<float>(hit->s_m);
    if (hit->distance_m > laser.max_range_m || std::abs(x) > half_fan_tan) continue;
    col.laser = true;
    const double r = std::max(hit->distance_m, 0.05);
    for (int k = 0; k < 2; ++k) {
      const double height = options_.height_above_floor_m + heights[k];
      const int tex_row = std::clamp(static_cast<int>(height / kWallTexelM), 0, kWallTextureRows - 1);
      const int tex_col = static_cast<int>(std::fmod(hit->s_m, kWallTexelM * kWallTextureCols) / kWallTexelM);
      const double albedo = wall_reflectance_.at<std::uint8_t>(tex_row, tex_col) / kMeanAlbedo;
      const double sigma = laser.min_sigma_px + laser.widening_px_per_m * r;
      // Line irradiance falls as 1 / r (the fan spreads the power along a longer line), the
      // water takes its share twice (out and back), a wall seen obliquely returns less, and
      // a wider line spreads the same energy over more rows.
      const double power = k == 0 ? 1.0 : laser.lower_power_ratio;
      col.peak_dn[k] = static_cast<float>(power * laser.peak_dn_at_1m / r * std::exp(-2.0 * c * r) *
                                          (0.3 + 0.7 * hit->cos_incidence) * albedo *
                                          laser.min_sigma_px / sigma);
      col.inv_sigma[k] = static_cast<float>(1.0 / sigma);
      // A tilted plane meets the wall higher by depth * tan(pitch) + lateral * tan(roll), with
      // lateral = x * depth to the camera's right.
      col.line_y[k] = static_cast<float>(-(heights[k] / col.depth_m) - (tan_pitch[k] + x * tan_roll[k]));
    }
  }
}

void ForwardCameraRenderer::renderBackground(cv::Mat& half) const {
  const float ambient = static_cast<float>(options_.ambient_dn) / kMeanAlbedo;
  const float cam_height = static_cast<float>(options_.height_above_floor_m);
  const float depth = static_cast<float>(options_.water_depth_m);
  const float inv_texel = static_cast<float>(1.0 / kWallTexelM);
  const float wrap = static_cast<float>(kWallTexelM * kWallTextureCols);
  float back[3];
  for (int ch = 0; ch < 3; ++ch) {
    back[ch] = kBackscatter[ch] * static_cast<float>(options_.ambient_dn * options_.backscatter);
  }
  const float surface = static_cast<float>(options_.surface_brightness);
  const bool caustics = options_.caustics > 0.0;
  const bool paint = options_.green_distractors > 0;
  std::size_t p = 0;
  for (int r = 0; r < half.rows; ++r) {
    auto* out = half.ptr<std::uint8_t>(r);
    for (int c = 0; c < half.cols; ++c, ++p, out += 3) {
      const BackgroundPixel& px = background_pixels_[p];
      const Column& col = columns_[px.column];
      if (!col.hit) {
        for (int ch = 0; ch < 3; ++ch) out[ch] = toByte(back[ch]);
        continue;
      }
      const float height = cam_height - px.y * col.depth_m;
      float distance = col.depth_m * px.ray_scale;
      float lit[3];
      if (height < 0.0f) {
        // The ray meets the floor before the wall.
        const float ahead_m = cam_height / px.y;
        distance = ahead_m * px.ray_scale;
        float light = ambient * kFloorAlbedo * 0.3f;
        if (caustics) light *= causticGain(col.s_m + ahead_m, ahead_m * 0.7f);
        for (int ch = 0; ch < 3; ++ch) lit[ch] = light * kWallTint[ch];
      } else if (height > depth) {
        // The underside of the surface, brighter than any wall.
        distance = (depth - cam_height) / -px.y * px.ray_scale;
        for (int ch = 0; ch < 3; ++ch) lit[ch] = surface * ambient * kMeanAlbedo * kSurfaceTint[ch];
      } else {
        float s = std::fmod(col.s_m, wrap);
        const int tc = std::min(static_cast<int>(s * inv_texel), kWallTextureCols - 1);
        const int tr = std::min(static_cast<int>(height * inv_texel), kWallTextureRows - 1);
        const float albedo = wall_texture_.ptr<std::uint8_t>(tr)[tc];
        // Daylight from above: walls are brighter towards the surface.
        float light = ambient * albedo * (0.3f + 0.7f * height / depth);
        if (caustics) light *= causticGain(s, height);
        const float green = paint ? wall_paint_.ptr<std::uint8_t>(tr)[tc] / 255.0f : 0.0f;
        for (int ch = 0; ch < 3; ++ch) {
          lit[ch] = light * (kWallTint[ch] + green * (kGreenPaintTint[ch] - kWallTint[ch]));
        }
      }
      const int d_cm = std::min(static_cast<int>(distance * 100.0f), kTransmissionCm);
      for (int ch = 0; ch < 3; ++ch) {
        const float t = transmission_[ch][d_cm];
        out[ch] = toByte(lit[ch] * t + back[ch] * (1.0f - t));
      }
    }
  }
}

float ForwardCameraRenderer::causticGain(float a_m, float b_m) const {
  // Three wave trains crossing at 120 degrees, drifting with time: where their crests meet,
  // the surface focuses daylight into the bright, sharp network that caustics are.
  const float k = static_cast<float>(2.0 * kPi / options_.caustics_cell_m);
  const float t = static_cast<float>(time_s_);
  const float w1 = std::cos(k * a_m + 1.3f * t);
  const float w2 = std::cos(k * (-0.5f * a_m + 0.866f * b_m) + 1.7f * t + 1.0f);
  const float w3 = std::cos(k * (-0.5f * a_m - 0.866f * b_m) + 1.1f * t + 2.0f);
  const float crest = std::max(0.0f, (w1 + w2 + w3 - 0.8f) / 2.2f);
  return 1.0f + static_cast<float>(options_.caustics) * 3.0f * crest * crest;
}

void ForwardCameraRenderer::renderLasers(cv::Mat& image) {
  const float fy = static_cast<float>(options_.intrinsics.fy_px);
  const int rows = image.rows;
  auto addLight = [](std::uint8_t* px, float intensity) {
    const float green = px[1] + intensity;
    const float over = std::max(0.0f, green - 255.0f);
    for (int ch = 0; ch < 3; ++ch) {
      px[ch] = toByte(px[ch] + kLaserCrosstalk[ch] * intensity + kSaturationBleed[ch] * over);
    }
  };
  for (int u = 0; u < image.cols; ++u) {
    for (int k = 0; k < 2; ++k) {
      line_rows_[k][u] = -1;
      if (!laser_on_[k]) continue;
      // Signed distance in undistorted pixels from the line, positive below it. It grows
      // with v down a column, so the line's row is found by bisection.
      auto offset = [&](int v, bool* valid) {
        const Column& col = columns_[map_column_.at<std::uint16_t>(v, u)];
        *valid = col.laser;
        return (map_.at<cv::Vec2f>(v, u)[1] - col.line_y[k]) * fy;
      };
      bool valid_lo = false;
      bool valid_hi = false;
      int lo = 0;
      int hi = rows - 1;
      if (!(offset(lo, &valid_lo) < 0.0f) || !(offset(hi, &valid_hi) > 0.0f)) continue;
      bool valid = true;
      while (hi - lo > 1 && valid) {
        const int mid = (lo + hi) / 2;
        (offset(mid, &valid) < 0.0f ? lo : hi) = mid;
      }
      if (!valid) continue;
      line_rows_[k][u] = lo;
      for (int dir = -1; dir <= 1; dir += 2) {
        for (int v = dir < 0 ? lo : hi; v >= 0 && v < rows; v += dir) {
          const Column& col = columns_[map_column_.at<std::uint16_t>(v, u)];
          if (!col.laser) break;
          const float d = (map_.at<cv::Vec2f>(v, u)[1] - col.line_y[k]) * fy * col.inv_sigma[k];
          if (std::abs(d) > 4.0f) break;
          addLight(image.ptr<std::uint8_t>(v) + 3 * u, col.peak_dn[k] * std::exp(-0.5f * d * d));
        }
      }
    }
  }
}

void ForwardCameraRenderer::renderGlints(cv::Mat& image) {
  const double expected = options_.glint_rate_hz / options_.rate_hz;
  int count = static_cast<int>(expected);
  if (random_.bernoulli(expected - count)) ++count;
  for (int g = 0; g < count; ++g) {
    const int k = static_cast<int>(random_.below(2));
    const int u0 = static_cast<int>(random_.below(static_cast<std::uint64_t>(image.cols)));
    const double sigma = random_.uniform(0.8, 2.2);
    const double peak = random_.uniform(150.0, 450.0);
    const int v0 = line_rows_[k][u0];
    if (v0 < 0) continue;  // a glint needs the laser to strike a wall there
    const int reach = static_cast<int>(std::ceil(3.0 * sigma));
    for (int v = std::max(0, v0 - reach); v <= std::min(image.rows - 1, v0 + reach); ++v) {
      auto* row = image.ptr<std::uint8_t>(v);
      for (int u = std::max(0, u0 - reach); u <= std::min(image.cols - 1, u0 + reach); ++u) {
        const double d2 = ((u - u0) * (u - u0) + (v - v0) * (v - v0)) / (sigma * sigma);
        const float value = static_cast<float>(peak * std::exp(-0.5 * d2));
        // Specular light is the laser's own green, strong enough to bloom towards white.
        row[3 * u + 0] = toByte(row[3 * u + 0] + 0.6f * value);
        row[3 * u + 1] = toByte(row[3 * u + 1] + value);
        row[3 * u + 2] = toByte(row[3 * u + 2] + 0.5f * value);
      }
    }
  }
}

cv::Mat ForwardCameraRenderer::render(const Pose2& world_from_body) {
  castColumns(worldFromCamera(world_from_body));
  time_s_ += 1.0 / options_.rate_hz;
  cv::Mat half(half_size_, CV_8UC3);
  renderBackground(half);
  cv::Mat image;
  cv::resize(half, image, cv::Size(options_.intrinsics.width_px, options_.intrinsics.height_px), 0,
             0, cv::INTER_LINEAR);
  renderLasers(image);
  renderGlints(image);
  if (exposure_ != 1.0) image.convertTo(image, -1, exposure_);  // saturates at 0 and 255
  noise_.apply(image, random_);
  return image;
}

void ForwardCameraRenderer::setLaserOn(int laser, bool on) {
  if (laser != 0 && laser != 1) throw std::invalid_argument("laser index " + std::to_string(laser) + " is not 0 or 1");
  laser_on_[laser] = on;
}

void ForwardCameraRenderer::setExposure(double relative) {
  CameraControls check;
  check.forward_exposure = relative;
  check.check();
  exposure_ = relative;
}

std::vector<double> ForwardCameraRenderer::trueDepths(const Pose2& world_from_body) const {
  const Pose2 camera = worldFromCamera(world_from_body);
  const Eigen::Vector2d forward = camera.rotation().col(0);
  const Eigen::Vector2d left = camera.rotation().col(1);
  const double half_fan_tan = std::tan(0.5 * options_.laser.fan_angle_rad);
  std::vector<double> depths(options_.intrinsics.width_px, std::numeric_limits<double>::quiet_NaN());
  for (int u = 0; u < options_.intrinsics.width_px; ++u) {
    const double x = (u - options_.intrinsics.cx_px) / options_.intrinsics.fx_px;
    if (std::abs(x) > half_fan_tan) continue;
    const double axial = std::sqrt(1.0 + x * x);
    const auto hit = tank_.castRay(camera.translation(), (forward - x * left) / axial,
                                   options_.laser.max_range_m);
    if (hit) depths[u] = hit->distance_m / axial;
  }
  return depths;
}

}  // namespace tankside::core
