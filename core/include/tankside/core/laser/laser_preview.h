#pragma once
// The rangefinder re-run on one frozen forward frame, as the station's frozen-frame view does
// at every `laser.*` edit: the options in force, the scan, what the method found on the way
// and the overlay drawn from both (laser_diagnostics.h). The rangefinder is rebuilt only when
// the options changed.

#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_diagnostics.h"
#include "tankside/core/laser/laser_rangefinder.h"

namespace tankside::core {

struct LaserPreviewResult {
  LaserRangefinderOptions options;
  LaserScan scan;
  LaserDiagnostics diagnostics;
  LaserOverlayGeometry overlay;
  std::string error;  // why the rangefinder refused the options or the frame; then nothing else is set
};

class LaserPreview {
 public:
  // `frame_bgr` (8-bit BGR of the camera's size) is kept as given.
  LaserPreview(const CameraModel& camera, cv::Mat frame_bgr);

  LaserPreviewResult run(const LaserRangefinderOptions& options);

  const cv::Mat& frame() const { return frame_; }
  const CameraModel& camera() const { return camera_; }

 private:
  CameraModel camera_;
  cv::Mat frame_;
  std::optional<LaserRangefinder> rangefinder_;
};

}  // namespace tankside::core
