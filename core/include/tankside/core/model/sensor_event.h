#pragma once
// The sensor event model: what every way in (vehicle link, mission log, text log, simulator)
// produces, and all that the pipeline consumes.
//
// Units: seconds, metres, radians. Body frame +x forward, +y left; headings counter-clockwise
// from world +x. Ground-truth events exist only in simulation and evaluation data; no
// estimator reads them (see isTruth()).

#include <cstdint>
#include <optional>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "tankside/core/model/pose2.h"
#include "tankside/core/model/range_scan.h"
#include "tankside/core/model/stamp.h"

namespace tankside::core {

struct EventHeader {
  Stamp capture;  // when the sensor measured, on the vehicle's clock
  Stamp receive;  // when the station received it
  // Increases by one per event of the same source; a gap means events were lost upstream.
  std::uint64_t sequence = 0;
};

// Forward camera frame with the two laser lines in view. 8-bit BGR.
struct ForwardFrame {
  EventHeader header{};
  cv::Mat image_bgr{};
};

// Downward camera frame looking at the floor. 8-bit BGR or 8-bit grey.
struct DownwardFrame {
  EventHeader header{};
  cv::Mat image{};
};

// Absolute heading from the compass, world frame.
struct HeadingMeasurement {
  EventHeader header{};
  double heading_rad = 0.0;
  double sigma_rad = 0.0;  // 0: use the configured compass noise
};

// Velocity odometry, held from its capture time until the next one (rblog `odom_vw`).
struct VelocityOdometry {
  EventHeader header{};
  double forward_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

// Body-frame pose increment since the previous one (rblog `odom_delta`).
struct PoseDeltaOdometry {
  EventHeader header{};
  Pose2 previous_from_current{};
};

// Body-frame translation since the previous one, from visual odometry (rblog `vo`), in the
// axes of the body at this event's capture; and the turn since the previous one where the
// source measured it (the refined visual odometry does; rblog `vo` carries none).
struct TranslationOdometry {
  EventHeader header{};
  Eigen::Vector2d delta_m = Eigen::Vector2d::Zero();
  // Covariance of delta_m; zero when the source gives none.
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  std::optional<double> rotation_rad{};  // counter-clockwise
  double rotation_variance_rad2 = 0.0;  // of rotation_rad; zero when the source gives none
};

// One landmark sighting in the body frame.
struct LandmarkSighting {
  double range_m = 0.0;
  double bearing_rad = 0.0;
  std::optional<int> id;  // known correspondence, only in datasets that have it
};

// Sightings taken at the same instant form one observation set.
struct LandmarkSightings {
  EventHeader header{};
  std::vector<LandmarkSighting> sightings{};
};

struct RangeScanEvent {
  EventHeader header{};
  RangeScan scan{};
};

// Pilot's command to the vehicle, each axis normalised to [-1, 1].
struct PilotCommand {
  EventHeader header{};
  double surge = 0.0;     // forward thrust
  double sway = 0.0;      // lateral thrust, + to the left
  double yaw_rate = 0.0;  // + counter-clockwise
};

// Ground-truth vehicle pose (simulation, motion capture). Evaluation only.
struct GroundTruthPose {
  EventHeader header{};
  Pose2 world_from_body{};
};

// Ground-truth landmark position. Evaluation only.
struct GroundTruthLandmark {
  EventHeader header{};
  int id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
};

using SensorEvent =
    std::variant<ForwardFrame, DownwardFrame, HeadingMeasurement, VelocityOdometry,
                 PoseDeltaOdometry, TranslationOdometry, LandmarkSightings, RangeScanEvent,
                 PilotCommand, GroundTruthPose, GroundTruthLandmark>;

const EventHeader& headerOf(const SensorEvent& event);
EventHeader& headerOf(SensorEvent& event);

// A stable lower-case name per kind ("forward_frame", "heading", ...), for logs and messages.
const char* eventKindName(const SensorEvent& event);

// True for the evaluation-only kinds that no estimator may read.
bool isTruth(const SensorEvent& event);

// Orders by capture stamp; ties keep the order of arrival when used with a stable sort.
bool capturedBefore(const SensorEvent& a, const SensorEvent& b);

}  // namespace tankside::core
