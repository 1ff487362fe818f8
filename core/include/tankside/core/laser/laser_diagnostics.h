#pragma once
// What the rangefinder looked at in one frame and what it found on the way to its LaserScan:
// the layers of the seed paper's method (section 3.4) that the station's frozen-frame view
// draws. Filled only when asked for (LaserRangefinder::measure's second argument), so a
// normal frame costs nothing more.
//
//   - the sampled columns (undistorted), m per segment, and the rows searched;
//   - per column, the maxima found: paper method, the n brightest green maxima above
//     laser.threshold; refined method, the rows of the line pair found in that column;
//   - their two groups: paper, the 2-means partition of the segment's maxima (eq. 7), upper
//     (smaller rows) 0 and lower 1; refined, the pair's upper and lower line;
//   - the fitted line rows, depth and each invalid segment's reason are the LaserScan's own
//     (upper_row_px, lower_row_px, depth_m, validity).
//
// laserOverlayGeometry() turns both into points of the distorted picture the camera shows.

#include <string>
#include <vector>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_scan.h"

namespace tankside::core {

struct LaserColumnMaximum {
  double row_px = 0.0;  // undistorted row
  int group = -1;       // 0 upper line, 1 lower line, -1 in no group (the segment had none)
};

struct LaserColumnTrace {
  int segment = 0;
  double column_px = 0.0;  // undistorted column
  std::vector<LaserColumnMaximum> maxima;
  // Refined method: the column's pair agreed with the segment's fit (paper: every column).
  bool used = false;
};

struct LaserDiagnostics {
  LaserMethod method = LaserMethod::kRefined;
  int row_begin = 0;  // undistorted rows searched: [row_begin, row_end)
  int row_end = 0;
  std::vector<LaserColumnTrace> columns;  // segment by segment, left to right
};

// A point of the distorted picture (pixels, the image the camera view shows).
struct PicturePoint {
  double u = 0.0;
  double v = 0.0;
};

struct LaserOverlayGeometry {
  // Each sampled column over the rows searched, as a short polyline (distortion bends it).
  std::vector<std::vector<PicturePoint>> columns;
  struct Maximum {
    PicturePoint at;
    int segment = 0;
    int group = -1;
  };
  std::vector<Maximum> maxima;
  struct Segment {
    int index = 0;
    SegmentValidity validity = SegmentValidity::kNoLine;
    // The fitted rows of the two lines across the segment's width (empty when none was fitted).
    std::vector<PicturePoint> upper;
    std::vector<PicturePoint> lower;
    std::string label;  // "1.42 m" for a reading, else the reason ("no_line", "out_of_range", ...)
    PicturePoint label_at;
  };
  std::vector<Segment> segments;
};

// `scan` and `diagnostics` from one LaserRangefinder::measure() on a frame of `camera`.
LaserOverlayGeometry laserOverlayGeometry(const LaserScan& scan, const LaserDiagnostics& diagnostics,
                                          const CameraModel& camera);

}  // namespace tankside::core
