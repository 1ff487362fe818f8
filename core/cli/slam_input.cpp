#include "slam_input.h"

#include <stdexcept>

#include "log_problems.h"
#include "tankside/core/log/logged_calibration.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/log/rblog_reader.h"

namespace tankside::cli {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

struct SlamInput::Source {
  std::vector<core::SensorEvent> events;            // a text log, read whole
  std::unique_ptr<core::log::McapReader> mission;   // a mission log, streamed
};

SlamInput SlamInput::open(const std::string& path) {
  SlamInput input;
  input.source_ = std::make_shared<Source>();
  if (endsWith(path, ".rblog")) {
    input.source_->events = core::readRblogFile(path);
    for (const auto& e : input.source_->events) {
      if (const auto* truth = std::get_if<core::GroundTruthPose>(&e)) {
        input.first_truth_ = truth->world_from_body;
        break;
      }
    }
    return input;
  }
  if (!endsWith(path, ".mcap")) {
    throw std::runtime_error(path + ": expected a .rblog text log or a .mcap mission log");
  }
  input.mission_ = true;
  input.source_->mission = openMissionLog(path);  // its errors name the path once
  const core::log::McapReader& reader = *input.source_->mission;
  for (const auto& p : reader.problems()) input.problems_.push_back(p.toString());
  input.forward_camera_ =
      core::log::readLoggedCalibration(reader, core::log::kForwardCalibrationTopic, &input.problems_);
  core::log::McapReadOptions truth_only;
  truth_only.topics = {core::log::kTruthPoseTopic};
  core::log::readSensorEvents(reader, truth_only, [&](core::SensorEvent&& e) {
    if (const auto* truth = std::get_if<core::GroundTruthPose>(&e)) input.first_truth_ = truth->world_from_body;
    return !input.first_truth_;
  });
  return input;
}

void SlamInput::forEach(const std::function<bool(core::SensorEvent&&)>& on_event) {
  if (!source_->mission) {
    for (const core::SensorEvent& e : source_->events) {
      core::SensorEvent copy = e;
      if (!on_event(std::move(copy))) return;
    }
    return;
  }
  const core::log::MissionReadReport report = core::log::readSensorEvents(*source_->mission, {}, on_event);
  for (const auto& p : report.problems) problems_.push_back(p.toString());
}

}  // namespace tankside::cli
