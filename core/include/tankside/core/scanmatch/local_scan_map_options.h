#pragma once
// Options of the local map a dense scan is matched against (local_scan_map.h), `scanmatch.map_*`.

namespace tankside::core {

struct LocalScanMapOptions {
  // Key scans kept in the map (at least 1): 8 key scans 0.3 m or 0.15 rad apart. Matched
  // to the scan before it alone (1, 0, 0: frame-to-frame), every small error of a match is
  // kept for good; against key scans placed by several matches, the heading drifts by a
  // quarter as much (LocalScanMap.KeyScansBoundTheHeadingDriftOfChainedMatches). With the
  // odometry's calibration, CARMEN EKF ATE: Intel 0.55 -> 0.44 m, ACES 1.95 -> 0.89 m; 4 key
  // scans are too few (ACES 2.0, Infinite Corridor 36.7 m), 6 to 12 all do better than 1
  // (README, "Dense laser logs"). A match costs about 1.4x as much.
  int key_scans = 8;
  // A scan becomes a key scan when the robot has moved this far, or turned this much, since
  // the last key scan (0 and 0: every scan is one; with one key scan, frame-to-frame matching).
  double key_travel_m = 0.3;
  double key_turn_rad = 0.15;
  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

}  // namespace tankside::core
