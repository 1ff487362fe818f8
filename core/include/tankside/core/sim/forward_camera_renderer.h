#pragma once
// Renders what the forward camera sees: the two green laser lines on the tank walls, the
// dimly and unevenly lit walls behind them, the water's haze, sensor noise and glints.
//
// Geometry: the camera looks horizontally along its optical axis (body +x turned by
// yaw_offset_rad), mounted at (offset_x_m, offset_y_m) in the body frame and
// height_above_floor_m above the floor. The two laser planes are horizontal, so parallel to
// each other and to the optical axis, at centre_offset_m +- baseline_m / 2 above it. On a
// wall at depth z (along the optical axis) a plane at height h draws its line at undistorted
// row cy - fy * h / z, the seed paper's eq. (3); the image is rendered in distorted pixel
// space through the plumb_bob model, so a rangefinder must undistort it first.

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/sim/sensor_noise.h"
#include "tankside/core/sim/sim_random.h"
#include "tankside/core/sim/tank_geometry.h"

namespace tankside::core {

struct LaserOptions {
  double baseline_m = 0.10;          // distance between the two planes
  double centre_offset_m = 0.0;      // midpoint of the planes above the optical axis
  double fan_angle_rad = 1.5707963267948966;  // 90 degree line generators
  double peak_dn_at_1m = 700.0;      // green peak on a mid-grey wall 1 m away in clear water
  double min_sigma_px = 1.0;         // line profile sigma close to the camera
  double widening_px_per_m = 0.5;    // forward scattering widens the line with distance
  double max_range_m = 8.0;          // no line is seen beyond this
  double lower_power_ratio = 1.0;    // the lower laser's power relative to the upper one's
  // Mounting errors against the calibrated geometry (horizontal, parallel planes): each
  // plane's pitch (its height grows by depth * tan(pitch), positive up) and roll (by lateral
  // offset * tan(roll), positive: higher on the camera's right), upper and lower plane.
  double upper_pitch_rad = 0.0005;
  double lower_pitch_rad = -0.0005;
  double upper_roll_rad = 0.001;
  double lower_roll_rad = -0.0005;

  void check() const;
  void makeClean();  // planes exactly as calibrated
};

struct ForwardCameraOptions {
  CameraIntrinsics intrinsics{640, 480, 562.0, 560.0, 321.7, 238.2};
  PlumbBobDistortion distortion{-0.28, 0.09, 0.0008, -0.0005, 0.0};
  double rate_hz = 30.0;
  double offset_x_m = 0.25;
  double offset_y_m = 0.0;
  double yaw_offset_rad = 0.0;
  double height_above_floor_m = 0.15;
  double water_depth_m = 1.2;        // the surface above the floor; walls reach it
  double attenuation_per_m = 0.15;   // turbidity: beam attenuation of green light
  double ambient_dn = 70.0;          // a mid-grey wall just below the surface, in 8-bit counts
  double noise_sigma_dn = 2.0;
  double glint_rate_hz = 0.5;        // specular glints on the lines, on average per second
  double wall_contrast = 1.0;        // 0: plain walls; 1: blotchy, grainy concrete
  double backscatter = 1.0;          // veiling light: the water's own glow; 0 in air
  double surface_brightness = 1.4;   // the surface seen from below, relative to a wall
  double caustics = 0.0;             // strength of moving caustic light on walls and floor
  double caustics_cell_m = 0.12;     // size of one cell of the caustic network
  int green_distractors = 0;         // green patches and stripes painted on the walls
  LaserOptions laser;

  void check() const;
  void makeClean() { laser.makeClean(); }  // the lasers mounted exactly as calibrated
  static ForwardCameraOptions clean() {
    ForwardCameraOptions options;
    options.makeClean();
    return options;
  }
  CameraModel camera() const { return CameraModel(intrinsics, distortion); }
};

class ForwardCameraRenderer {
 public:
  // `tank` must outlive the renderer. Throws std::invalid_argument for bad options.
  ForwardCameraRenderer(const ForwardCameraOptions& options, const TankGeometry& tank,
                        std::uint64_t seed);

  // One 8-bit BGR frame for the vehicle at `world_from_body`. Consumes random numbers (noise,
  // glints), so frames depend on the order they are rendered in, as a real camera's do.
  cv::Mat render(const Pose2& world_from_body);

  // Runtime controls (camera_controls.h), from the next frame on: a laser that is off draws
  // no line and no glint; the exposure (1 = nominal) scales the light collected, before the
  // sensor's noise, clipped at 255. Throws std::invalid_argument for a bad laser index or an
  // exposure outside CameraControls' range.
  void setLaserOn(int laser, bool on);  // 0: upper, 1: lower
  void setExposure(double relative);
  bool laserOn(int laser) const { return laser_on_[laser == 0 ? 0 : 1]; }
  double exposure() const { return exposure_; }

  // The true wall depth along the optical axis for every undistorted column u (normalised
  // x = (u - cx) / fx), NaN where the laser reaches no wall within max_range_m (no line).
  std::vector<double> trueDepths(const Pose2& world_from_body) const;

  const ForwardCameraOptions& options() const { return options_; }
  const CameraModel& camera() const { return camera_; }

 private:
  // The ray cast at one normalised x, recomputed per frame.
  struct Column {
    bool hit = false;         // the camera sees a wall
    bool laser = false;       // and the lasers reach it
    float depth_m = 0.0f;     // along the optical axis
    float s_m = 0.0f;         // arc length on the wall, for its texture
    float line_y[2] = {0.0f, 0.0f};   // normalised y of the upper and lower line
    float peak_dn[2] = {0.0f, 0.0f};
    float inv_sigma[2] = {1.0f, 1.0f};  // per undistorted pixel
  };
  // Fixed per half-resolution background pixel.
  struct BackgroundPixel {
    float y = 0.0f;            // normalised y
    float ray_scale = 1.0f;    // 3D ray length per unit depth, sqrt(1 + x^2 + y^2)
    std::uint16_t column = 0;  // grid column
  };
  Pose2 worldFromCamera(const Pose2& world_from_body) const;
  void castColumns(const Pose2& world_from_camera);
  void renderBackground(cv::Mat& half) const;
  void renderLasers(cv::Mat& image);
  void renderGlints(cv::Mat& image);
  // Relative caustic light at wall arc length s and height h (or floor x, y) at time t.
  float causticGain(float a_m, float b_m) const;

  ForwardCameraOptions options_;
  const TankGeometry& tank_;
  CameraModel camera_;
  SimRandom random_;
  SensorNoise noise_;
  cv::Mat map_;                 // CV_32FC2 normalised coordinates per pixel
  cv::Mat map_column_;          // CV_16UC1 grid column of each pixel
  std::vector<BackgroundPixel> background_pixels_;
  cv::Size half_size_;
  cv::Mat wall_texture_;        // CV_8UC1, rows: height above floor, cols: arc length (wraps)
  cv::Mat wall_reflectance_;    // the same, smoothed to the scale of a laser line's width
  cv::Mat wall_paint_;          // CV_8UC1, same layout: 255 where green paint covers the wall
  double time_s_ = 0.0;         // advances by one frame period per render
  std::vector<float> transmission_[3];  // per channel, by distance in centimetres
  double grid_x0_ = 0.0;
  double grid_dx_ = 0.0;
  std::vector<Column> columns_;
  std::vector<int> line_rows_[2];  // per image column and laser, -1 when no line
  bool laser_on_[2] = {true, true};
  double exposure_ = 1.0;
};

}  // namespace tankside::core
