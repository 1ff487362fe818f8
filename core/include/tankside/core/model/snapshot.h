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

// One pairing of the step's observation set: what was seen (body frame, range and bearing)
// and the landmark it was associated with (-1: a new landmark or rejected).
struct AssociationLink {
  double range_m = 0.0;
  double bearing_rad = 0.0;
  int landmark_id = -1;
};

struct PipelineDiagnostics {
  double laser_ms = 0.0;  // the rangefinder on the last forward frame
  double vo_ms = 0.0;     // the visual odometry on the last downward frame
  double slam_ms = 0.0;   // the filter (and scan matching) on the step's last event
  int valid_segments = 0;
  double vo_score = 0.0;
  bool vo_valid = false;
  double effective_sample_size = 0.0;  // FastSLAM only
  std::uint64_t dropped_frames = 0;    // camera frames the source dropped so far (live)
  // The pipeline's remarks so far, each kind once with its first cause ("forward frames
  // refused by the rangefinder: ..."), not only this step's.
  std::vector<std::string> notes;
};

// The filter's check of its own consistency (slam/consistency_monitor.h): the normalised
// innovation squared of its recent pairings against their chi-square bounds. "overconfident"
// means the drawn uncertainty (ellipse, particle cloud) is smaller than the filter's errors:
// the station should not let a pilot trust it.
struct FilterConsistency {
  std::string state = "unknown";  // unknown | consistent | overconfident | pessimistic
  double nis_ratio = 0.0;         // windowed NIS per degree of freedom (1 when consistent)
  double upper_ratio = 0.0;       // the bound above which the state is overconfident
  std::uint64_t recoveries = 0;   // times the filter widened its pose uncertainty to recover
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
  std::vector<LineFeature> lines;      // of the last scan whose corners reached the filter
  std::vector<CornerFeature> corners;  // ... each with its associated landmark
  std::vector<AssociationLink> links;  // the pairings of the last observation set
  std::optional<Pose2> truth;  // for display only, when the source has it
  PipelineDiagnostics diagnostics;
  FilterConsistency consistency;
  // Dead reckoning (visual odometry + compass, no map) run beside the filter on the same
  // events (a "deadreckon" runner among SensorPipelineOptions::more_filters), for the
  // station's comparison track and plots; empty where it is not run.
  std::optional<Pose2> dead_reckoning;
  Eigen::Matrix3d dead_reckoning_covariance = Eigen::Matrix3d::Zero();
};

using SnapshotPtr = std::shared_ptr<const Snapshot>;

}  // namespace tankside::core
