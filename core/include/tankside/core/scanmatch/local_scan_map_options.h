#pragma once
// Options of the local map a dense scan is matched against (local_scan_map.h), `scanmatch.map_*`.

namespace tankside::core {

struct LocalScanMapOptions {
  // Key scans kept in the map (at least 1). The defaults (1, 0, 0) are frame-to-frame
  // matching: 8 key scans 0.3 m or 0.15 rad apart are better on CARMEN Intel, ACES and the
  // Infinite Corridor with the EKF, but cost 1.4x per match and take FastSLAM on Intel from
  // 0.64 to 1.26 m (README, "Dense laser logs").
  int key_scans = 1;
  // A scan becomes a key scan when the robot has moved this far, or turned this much, since
  // the last key scan (0 and 0: every scan is one; with one key scan, frame-to-frame matching).
  double key_travel_m = 0.0;
  double key_turn_rad = 0.0;
  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

}  // namespace tankside::core
