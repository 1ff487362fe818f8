#include "tankside/core/model/sensor_event.h"

#include <type_traits>

namespace tankside::core {

namespace {

template <typename T>
constexpr const char* kindName() {
  if constexpr (std::is_same_v<T, ForwardFrame>) return "forward_frame";
  if constexpr (std::is_same_v<T, DownwardFrame>) return "downward_frame";
  if constexpr (std::is_same_v<T, HeadingMeasurement>) return "heading";
  if constexpr (std::is_same_v<T, VelocityOdometry>) return "odom_vw";
  if constexpr (std::is_same_v<T, PoseDeltaOdometry>) return "odom_delta";
  if constexpr (std::is_same_v<T, TranslationOdometry>) return "vo";
  if constexpr (std::is_same_v<T, LandmarkSightings>) return "landmarks";
  if constexpr (std::is_same_v<T, RangeScanEvent>) return "scan";
  if constexpr (std::is_same_v<T, PilotCommand>) return "pilot_command";
  if constexpr (std::is_same_v<T, GroundTruthPose>) return "truth";
  if constexpr (std::is_same_v<T, GroundTruthLandmark>) return "truth_landmark";
}

}  // namespace

const EventHeader& headerOf(const SensorEvent& event) {
  return std::visit([](const auto& e) -> const EventHeader& { return e.header; }, event);
}

EventHeader& headerOf(SensorEvent& event) {
  return std::visit([](auto& e) -> EventHeader& { return e.header; }, event);
}

const char* eventKindName(const SensorEvent& event) {
  return std::visit([](const auto& e) { return kindName<std::decay_t<decltype(e)>>(); }, event);
}

bool isTruth(const SensorEvent& event) {
  return std::holds_alternative<GroundTruthPose>(event) ||
         std::holds_alternative<GroundTruthLandmark>(event);
}

bool capturedBefore(const SensorEvent& a, const SensorEvent& b) {
  return headerOf(a).capture < headerOf(b).capture;
}

}  // namespace tankside::core
