#pragma once
// The laser-line rangefinder: one forward frame in, one LaserScan out (seed paper section 3).
//
// The undistorted image is cut into `segments` vertical strips; in each, m columns are read
// (undistorted on the fly, see undistorted_column_sampler.h), the two laser lines located and
// their separation turned into a depth, z = baseline * fy / separation (eq. 4), with the
// depth's uncertainty from eq. (9). LaserMethod::kPaper does this as the paper wrote it;
// LaserMethod::kRefined (the default) finds the lines as narrow green ridges, keeps only
// pairs that fit the lasers' geometry, locates them to a fraction of a pixel and fits the
// segment robustly, saying why when it cannot.

#include <vector>

#include <opencv2/core/mat.hpp>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_diagnostics.h"
#include "tankside/core/laser/laser_options.h"
#include "tankside/core/laser/laser_scan.h"
#include "tankside/core/laser/undistorted_column_sampler.h"

namespace tankside::core {

// Working memory of the ridge search, kept between frames.
struct LaserRidgeScratch {
  std::vector<float> smooth;
  std::vector<float> ridge;
  std::vector<float> prefix;
  std::vector<float> noise;
};

class LaserRangefinder {
 public:
  // Throws std::invalid_argument for options that check() refuses, and when the strips need
  // more columns (segments x columns_per_segment, x profile_width_px for refined) than the
  // camera's image has.
  LaserRangefinder(const CameraModel& camera, const LaserRangefinderOptions& options);

  // Throws std::invalid_argument when the frame is not 8-bit BGR of the calibration's size.
  // A frame without laser light is not an error: its segments come back invalid (no_line).
  // With `diagnostics`, also what was looked at and found on the way (laser_diagnostics.h).
  LaserScan measure(const cv::Mat& frame_bgr, LaserDiagnostics* diagnostics = nullptr);

  const LaserRangefinderOptions& options() const { return options_; }
  const CameraModel& camera() const { return camera_; }
  // Undistorted columns examined in segment `segment` (for overlays).
  std::vector<double> columnsOf(int segment) const;
  // The pixels the refined method reads: its columns, over the rows where a wall between
  // min_depth_m and max_depth_m can put the lines (benchmarks, overlays).
  const UndistortedColumnSampler& sampler() const { return sampler_; }

 private:
  LaserScan measurePaper(const cv::Mat& frame_bgr, LaserDiagnostics* diagnostics);
  LaserScan measureRefined(const cv::Mat& frame_bgr, LaserDiagnostics* diagnostics);
  LaserScan emptyScan() const;
  void finishSegment(LaserSegment& segment, double separation_px, double separation_sigma_px,
                     double midpoint_px) const;

  CameraModel camera_;
  LaserRangefinderOptions options_;
  int column_width_px_ = 1;  // adjacent columns averaged into one profile (refined)
  UndistortedColumnSampler sampler_;
  std::vector<float> green_;  // reused between frames
  std::vector<float> profile_;
  LaserRidgeScratch scratch_;
};

}  // namespace tankside::core
