#pragma once
// Options of the local map a dense scan is matched against (local_scan_map.h), `scanmatch.map_*`.

namespace tankside::core {

struct LocalScanMapOptions {
  // Key scans kept in the map (at least 1).
  int key_scans = 8;
  // A scan becomes a key scan when the robot has moved this far, or turned this much, since
  // the last key scan (0 and 0: every scan is one; with one key scan, frame-to-frame matching).
  double key_travel_m = 0.3;
  double key_turn_rad = 0.15;
  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

}  // namespace tankside::core
