#include "tankside/core/scanmatch/local_scan_map.h"

#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "tankside/core/model/angle.h"
#include "tankside/core/scanmatch/scan_match_parameters.h"

namespace tankside::core {

namespace {
// Cell of the thinning of overlapping key scans: about a point's own noise (scanmatch.point_sigma_m).
constexpr double kVoxelM = 0.05;
}  // namespace

void LocalScanMapOptions::check() const {
  const ParameterRegistry& specs = scanMatchParameterCatalogue();
  requireParameterValue(specs, "scanmatch.map_key_scans", key_scans);
  requireParameterValue(specs, "scanmatch.map_key_travel_m", key_travel_m);
  requireParameterValue(specs, "scanmatch.map_key_turn_rad", key_turn_rad);
}

LocalScanMap::LocalScanMap(LocalScanMapOptions options) : options_(options) { options_.check(); }

void LocalScanMap::clear() {
  keys_.clear();
  reference_ = PreparedScan{};
  reference_is_newest_key_ = false;
}

void LocalScanMap::add(PreparedScan scan, const Pose2& previous_from_scan, bool matched) {
  if (keys_.empty()) {
    keys_.push_back({std::move(scan), Pose2()});
    rebuild();
    return;
  }
  const Pose2 scan_from_previous = previous_from_scan.inverse();
  for (Key& key : keys_) key.latest_from_key = scan_from_previous * key.latest_from_key;
  const Pose2& newest = keys_.back().latest_from_key;
  const bool spaced = newest.translation().norm() >= options_.key_travel_m ||
                      std::abs(wrapAngle(newest.theta())) >= options_.key_turn_rad;
  if (!matched || spaced) {
    keys_.push_back({std::move(scan), Pose2()});
    while (static_cast<int>(keys_.size()) > options_.key_scans) keys_.pop_front();
  }
  rebuild();
}

void LocalScanMap::rebuild() {
  reference_ = PreparedScan{};
  const Pose2& only = keys_.front().latest_from_key;
  reference_is_newest_key_ = keys_.size() == 1 && only.translation().isZero() && only.theta() == 0.0;
  if (reference_is_newest_key_) return;  // no copy, no second grid, on the default path
  std::size_t count = 0;
  for (const Key& key : keys_) count += key.scan.points_m.size();
  reference_.points_m.reserve(count);
  reference_.normals.reserve(count);
  reference_.normal_variances_rad2.reserve(count);
  // Where key scans overlap (the same wall seen from each), one point per kVoxelM cell is
  // enough and keeps the nearest-point queries about as cheap as against one scan: the newest
  // key scan's points first, the older ones only where the newer left a cell empty.
  std::unordered_set<std::int64_t> occupied;
  occupied.reserve(count);
  for (auto key = keys_.rbegin(); key != keys_.rend(); ++key) {
    const Eigen::Matrix2d rotation = key->latest_from_key.rotation();
    const Eigen::Vector2d translation = key->latest_from_key.translation();
    for (std::size_t i = 0; i < key->scan.points_m.size(); ++i) {
      // Only points with a normal are ever paired with; the others are left out.
      if (key->scan.normals[i].isZero()) continue;
      const Eigen::Vector2d p = rotation * key->scan.points_m[i] + translation;
      const auto cx = static_cast<std::int64_t>(std::floor(p.x() / kVoxelM));
      const auto cy = static_cast<std::int64_t>(std::floor(p.y() / kVoxelM));
      if (keys_.size() > 1 && !occupied.insert(cx * 4000003 + cy).second) continue;
      reference_.points_m.push_back(p);
      reference_.normals.push_back(rotation * key->scan.normals[i]);
      reference_.normal_variances_rad2.push_back(key->scan.normal_variances_rad2[i]);
    }
  }
  reference_.grid = buildPointGrid(reference_.points_m, reference_.normals);
}

}  // namespace tankside::core
