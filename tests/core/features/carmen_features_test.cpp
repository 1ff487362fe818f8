// The dense-scan path on real data: the CARMEN Intel Research Lab log (180-beam SICK scans in
// a cluttered office floor). Skipped when the data set is not on this machine.
#include <cstdio>
#include <filesystem>
#include <map>
#include <variant>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "tankside/core/features/feature_extractor.h"
#include "tankside/core/log/rblog_reader.h"

namespace tankside::core {
namespace {

constexpr const char* kCarmenPath = "/work/shared/datasets/carmen/carmen_intel.rblog";

TEST(CarmenFeatures, CornersOnARealDenseLog) {
  if (!std::filesystem::exists(kCarmenPath)) GTEST_SKIP() << kCarmenPath << " is not here";
  const std::vector<SensorEvent> events = readRblogFile(kCarmenPath);
  const FeatureExtractor extractor(FeatureOptions::forProfile(FeatureProfile::kDense));

  // Scans paired with the corrected pose logged at the same time, to check that corners are
  // places in the world and not accidents of one scan.
  std::map<double, Pose2> truth;
  for (const SensorEvent& e : events) {
    if (const auto* t = std::get_if<GroundTruthPose>(&e)) {
      truth[t->header.capture.seconds()] = t->world_from_body;
    }
  }
  int scans = 0;
  int scans_with_corner = 0;
  int corners = 0;
  int lines = 0;
  int repeated = 0;
  int checked = 0;
  std::vector<Eigen::Vector2d> previous_world;
  for (const SensorEvent& e : events) {
    const auto* scan_event = std::get_if<RangeScanEvent>(&e);
    if (scan_event == nullptr) continue;
    const ScanFeatures f = extractor.extract(scan_event->scan);
    ++scans;
    lines += static_cast<int>(f.lines.lines.size());
    corners += static_cast<int>(f.corners.size());
    scans_with_corner += f.corners.empty() ? 0 : 1;
    for (const DetectedCorner& c : f.corners) {
      EXPECT_GT(c.feature.covariance_range_bearing.determinant(), 0.0);
      EXPECT_GT(c.feature.range_m, 0.0);
    }
    const auto pose = truth.find(scan_event->header.capture.seconds());
    std::vector<Eigen::Vector2d> world;
    if (pose != truth.end()) {
      for (const DetectedCorner& c : f.corners) {
        world.push_back(pose->second.transformFrom(c.feature.position_m));
      }
      // A corner seen again in the next scan (0.1-0.5 s later) lies within 0.2 m of itself.
      for (const auto& w : world) {
        if (previous_world.empty()) break;
        ++checked;
        for (const auto& p : previous_world) {
          if ((p - w).norm() < 0.2) {
            ++repeated;
            break;
          }
        }
      }
    }
    previous_world = world;
  }
  std::printf("CARMEN Intel: %d scans, %d lines (%.2f per scan), %d corners (%.2f per scan), "
              "%d scans with a corner (%.1f %%), %d of %d corners repeated from the previous scan "
              "(%.1f %%)\n",
              scans, lines, static_cast<double>(lines) / scans, corners,
              static_cast<double>(corners) / scans, scans_with_corner,
              100.0 * scans_with_corner / scans, repeated, checked,
              checked > 0 ? 100.0 * repeated / checked : 0.0);
  ASSERT_EQ(scans, 910);
  // A cluttered office seen at 1 degree: furniture hides many room corners, so a corner in
  // about one scan of four is what the geometry allows; far fewer means lines are being lost.
  EXPECT_GT(scans_with_corner, scans / 5);
  EXPECT_LT(static_cast<double>(corners) / scans, 8.0);
  ASSERT_GT(checked, 0);
  EXPECT_GT(static_cast<double>(repeated) / checked, 0.6);
}

}  // namespace
}  // namespace tankside::core
