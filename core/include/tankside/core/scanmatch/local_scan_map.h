#pragma once
// The reference a dense scan is matched against: the last few key scans, placed by the
// matches that linked them, in the frame of the latest scan.
//
// Matching every scan to the one before chains one small error per scan: a heading bias of a
// hundredth of a degree per match is degrees after a long corridor at a scan every few
// centimetres. Matching against key scans instead (a scan joins the map only once the robot
// has travelled `key_travel_m` or turned `key_turn_rad` since the last key scan) chains one
// error per key scan, and a map of several of them sees walls over metres, not centimetres.
// With one key scan and no spacing (the defaults of a bare LocalScanMapOptions), it is
// frame-to-frame matching.
//
// The reference is expressed in the latest scan's frame so that the odometry since that scan
// stays the match's prior: after each scan, add() moves the key scans by the motion the match
// (or, refused, the odometry) gave, and rebuilds the reference's points, normals and grid.

#include <deque>

#include "tankside/core/model/pose2.h"
#include "tankside/core/scanmatch/local_scan_map_options.h"
#include "tankside/core/scanmatch/scan_matcher.h"

namespace tankside::core {

class LocalScanMap {
 public:
  // Throws std::invalid_argument when the options are refused by check().
  explicit LocalScanMap(LocalScanMapOptions options);

  bool empty() const { return keys_.empty(); }
  // The key scans' points with normals, in the frame of the latest scan added.
  const PreparedScan& reference() const { return reference_is_newest_key_ ? keys_.back().scan : reference_; }
  // Adds the newest scan, `previous_from_scan` being its pose in the frame of the scan added
  // before it (the match's increment, or the odometry's; ignored for the first scan). A scan
  // whose match was refused (`matched` false) becomes a key scan whatever its spacing: the
  // map it could not be matched to is of no use to the next one.
  void add(PreparedScan scan, const Pose2& previous_from_scan, bool matched = true);
  void clear();
  int keyScans() const { return static_cast<int>(keys_.size()); }

 private:
  struct Key {
    PreparedScan scan;
    Pose2 latest_from_key;  // the key scan's pose in the latest scan's frame
  };
  void rebuild();

  LocalScanMapOptions options_;
  std::deque<Key> keys_;
  PreparedScan reference_;
  // One key scan in the latest frame (frame-to-frame matching): it is the reference as prepared.
  bool reference_is_newest_key_ = false;
};

}  // namespace tankside::core
