#pragma once
// The immutable state that the pipeline publishes after each step and the station draws.
//
// World frame for poses and landmarks; body frame for the scan, lines and corners of the
// current step. Published as std::shared_ptr<const Snapshot>, never modified afterwards.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"
#include "tankside/core/model/range_scan.h"
#include "tankside/core/model/stamp.h"

namespace tankside::core {

struct LandmarkEstimate {
  int id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  int sightings = 0;
  bool permanent = false;  // tentative landmarks become permanent after consistent sightings
};

struct ParticleState {
  Pose2 world_from_body{};
  double weight = 0.0;
};

// A line fitted to the current scan, body frame.
struct LineFeature {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_m = Eigen::Vector2d::Zero();
  int inliers = 0;
};

// A corner extracted from two lines of the current scan, body frame.
struct CornerFeature {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double range_m = 0.0;
  double bearing_rad = 0.0;
  Eigen::Matrix2d covariance_range_bearing = Eigen::Matrix2d::Zero();
  double angle_rad = 0.0;  // angle between the two lines
  int associated_landmark = -1;  // -1: not associated (new or rejected)
};

struct PipelineDiagnostics {
  double laser_ms = 0.0;
  double vo_ms = 0.0;
  double slam_ms = 0.0;
  int valid_segments = 0;
  double vo_score = 0.0;
  bool vo_valid = false;
  double effective_sample_size = 0.0;  // FastSLAM only
  std::uint64_t dropped_frames = 0;
  std::vector<std::string> notes;  // per-step remarks ("no laser light", ...)
};

struct Snapshot {
  Stamp stamp;
  std::uint64_t step = 0;
  std::string filter;  // "ekf", "fastslam", "deadreckon"
  Pose2 world_from_body{};
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
  std::vector<LandmarkEstimate> landmarks;
  std::vector<ParticleState> particles;
  RangeScan scan;
  std::vector<LineFeature> lines;
  std::vector<CornerFeature> corners;
  std::optional<Pose2> truth;  // for display only, when the source has it
  PipelineDiagnostics diagnostics;
  // Dead reckoning (visual odometry + compass, no map) run beside the filter on the same
  // events, for comparison; empty where it is not run.
  std::optional<Pose2> dead_reckoning;
  Eigen::Matrix3d dead_reckoning_covariance = Eigen::Matrix3d::Zero();
};

using SnapshotPtr = std::shared_ptr<const Snapshot>;

}  // namespace tankside::core
