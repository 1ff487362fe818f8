#pragma once
// The channels of a Tankside mission log: one topic per kind of record, each with its
// protobuf message type. Other tools find data by these names, so they change only with the
// log's format version (kMissionLogProfile).

namespace tankside::core::log {

// The MCAP header's profile field: a custom profile, "x-" prefixed as the format asks.
inline constexpr const char* kMissionLogProfile = "x-tankside-1";

inline constexpr const char* kForwardImageTopic = "/forward_camera/image";
inline constexpr const char* kDownwardImageTopic = "/downward_camera/image";
inline constexpr const char* kForwardCalibrationTopic = "/forward_camera/calibration";
inline constexpr const char* kDownwardCalibrationTopic = "/downward_camera/calibration";
inline constexpr const char* kHeadingTopic = "/compass/heading";
inline constexpr const char* kVelocityOdometryTopic = "/odometry/velocity";
inline constexpr const char* kPoseDeltaOdometryTopic = "/odometry/pose_delta";
inline constexpr const char* kTranslationOdometryTopic = "/odometry/visual";
inline constexpr const char* kLandmarksTopic = "/landmarks";
inline constexpr const char* kRangeScanTopic = "/laser/scan";
inline constexpr const char* kPilotCommandTopic = "/pilot/command";
inline constexpr const char* kTruthPoseTopic = "/truth/pose";
inline constexpr const char* kTruthLandmarkTopic = "/truth/landmark";
inline constexpr const char* kLaserResultTopic = "/laser/result";
inline constexpr const char* kVisualOdometryResultTopic = "/vo/result";
inline constexpr const char* kSlamEstimateTopic = "/slam/estimate";
inline constexpr const char* kParameterChangeTopic = "/station/parameter_change";
inline constexpr const char* kBookmarkTopic = "/station/bookmark";
inline constexpr const char* kLinkStatisticsTopic = "/station/link_statistics";
// The tank's outline (tankside.TankOutline), once at the start of each file.
inline constexpr const char* kTankOutlineTopic = "/tank/outline";
// The vehicle's description as a live link delivered it (tankside.link.VehicleDescription,
// net/PROTOCOL.md), copied by the recorder of the link; its outline reads as a TankOutline.
inline constexpr const char* kVehicleDescriptionTopic = "/vehicle/description";

// Frame ids of the camera messages (foxglove.CompressedImage.frame_id).
inline constexpr const char* kForwardCameraFrame = "forward_camera";
inline constexpr const char* kDownwardCameraFrame = "downward_camera";

}  // namespace tankside::core::log
