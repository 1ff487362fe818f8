#pragma once
// Renders the downward camera: the floor texture seen from above at the vehicle's pose, with
// vignetting, sensor noise and motion blur; through water that dims the floor and adds the
// lamp's backscatter, with marine snow (particles lit close to the lens), lamp flicker and an
// auto-exposure that follows the scene's brightness a few frames late.
//
// The vehicle's attitude (DownwardView): the camera's height above the floor is the nominal
// height_above_floor_m plus the altitude offset, so the true metres per pixel follow the
// altitude while a visual odometry calibrated at the nominal height assumes the nominal scale;
// pitch and roll move the point the optical axis meets on the floor by height * tan(angle)
// (perspective keystone, under a percent at a few degrees, is left out).
//
// Axes (the seed paper's eq. 14 with a positive scale): the image's up direction (-v) is the
// body's forward (+x) and its right (+u) is the body's right (-y). A floor point at body
// (x, y) below a camera mounted at (offset_x_m, offset_y_m) appears at
//   u = cx - (y - offset_y_m) / m_per_px,   v = cy - (x - offset_x_m) / m_per_px,
// with m_per_px = height_above_floor_m / focal_px and (cx, cy) the image centre. So when the
// vehicle moves forward by dx, the floor moves down the image by dv = dx / m_per_px.

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "tankside/core/model/pose2.h"
#include "tankside/core/sim/floor_texture.h"
#include "tankside/core/sim/sensor_noise.h"
#include "tankside/core/sim/sim_random.h"

namespace tankside::core {

struct DownwardCameraOptions {
  int width_px = 640;
  int height_px = 480;
  double focal_px = 400.0;
  double rate_hz = 30.0;
  double height_above_floor_m = 0.4;  // with focal_px: 1 mm per pixel
  double offset_x_m = 0.0;
  double offset_y_m = 0.0;
  double brightness = 1.0;            // gain of the vehicle's floor light
  double vignetting = 0.35;           // relative darkening in the image corners
  double noise_sigma_dn = 2.0;
  bool motion_blur = true;
  double exposure_s = 0.008;          // blur length = image speed * exposure
  double attenuation_per_m = 0.15;    // the water's, over the lamp-floor-camera path (2 x height)
  double backscatter_dn = 40.0;       // the lamp's light scattered back by the water, fully turbid
  double marine_snow_per_frame = 8.0; // particles lit near the lens, on average per frame
  double flicker_sigma = 0.02;        // relative frame-to-frame change of the lamp's output
  bool auto_exposure = true;          // the camera's gain follows the scene's mean brightness
  double auto_exposure_time_s = 0.5;  // ... with this time constant

  void check() const;
  // Today's idealised camera: no blur, clear water, no snow, steady lamp, fixed exposure.
  void makeClean();
  static DownwardCameraOptions clean() {
    DownwardCameraOptions options;
    options.makeClean();
    return options;
  }
  double metresPerPixel() const { return height_above_floor_m / focal_px; }
};

// The vehicle's attitude as the downward camera feels it (vehicle_disturbance.h).
struct DownwardView {
  double altitude_offset_m = 0.0;
  double pitch_rad = 0.0;  // nose up
  double roll_rad = 0.0;   // right side down
};

// Where the floor moved between two frames, at the image centre: a floor point seen at
// (cx, cy) in the previous frame is seen at (cx + du, cy + dv) in the current one; the floor
// turned by -dtheta in the image as the vehicle turned by dtheta.
struct DownwardShift {
  double du_px = 0.0;
  double dv_px = 0.0;
  double dtheta_rad = 0.0;
};

class DownwardCameraRenderer {
 public:
  // `floor` must outlive the renderer.
  DownwardCameraRenderer(const DownwardCameraOptions& options, const FloorTexture& floor,
                         std::uint64_t seed);

  // One 8-bit BGR frame. body_velocity_mps feeds the motion blur only (rotation blur is left
  // out: at a small vehicle's yaw rates it stays under a pixel).
  cv::Mat render(const Pose2& world_from_body,
                 const Eigen::Vector2d& body_velocity_mps = Eigen::Vector2d::Zero(),
                 const DownwardView& view = {});

  // The image position of a world floor point seen from `world_from_body`.
  Eigen::Vector2d pixelOf(const Pose2& world_from_body, const Eigen::Vector2d& world_m,
                          const DownwardView& view = {}) const;
  DownwardShift trueShift(const Pose2& previous, const Pose2& current, const DownwardView& previous_view = {},
                          const DownwardView& current_view = {}) const;
  // The true metres per pixel at this attitude.
  double metresPerPixel(const DownwardView& view) const;

  // The exposure relative to the nominal one (camera_controls.h), from the next frame on: it
  // scales the image on top of the auto-exposure's gain (which does not undo it), clipped at
  // 255. Throws std::invalid_argument outside CameraControls' range.
  void setExposure(double relative);
  double exposure() const { return exposure_; }

  const DownwardCameraOptions& options() const { return options_; }

 private:
  DownwardCameraOptions options_;
  const FloorTexture& floor_;
  SimRandom random_;
  SensorNoise noise_;
  // Body-frame floor point under the image centre.
  Eigen::Vector2d centreOnFloor(const DownwardView& view) const;
  void addMarineSnow(cv::Mat& grey_f);

  cv::Mat vignette_;  // CV_32FC1 gain per pixel
  SimRandom effects_random_;    // snow and flicker, apart from the noise's stream
  double exposure_gain_ = 1.0;  // the auto-exposure's current gain
  double exposure_ = 1.0;       // the setting's, on top
  double target_mean_dn_ = -1.0;  // what it aims at: the first frame's mean brightness
};

}  // namespace tankside::core
