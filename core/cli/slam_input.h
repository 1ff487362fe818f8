#pragma once
// What `slam` (and `eval`) read: a .rblog text log or a .mcap mission log, as one stream of
// sensor events with what is known before it starts (the first truth pose, the forward
// camera's calibration).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/model/sensor_event.h"

namespace tankside::cli {

class SlamInput {
 public:
  // Throws std::runtime_error (or the reader's own error) naming the file and why.
  static SlamInput open(const std::string& path);

  // Calls `on_event` for every event in log order until it returns false.
  void forEach(const std::function<bool(core::SensorEvent&&)>& on_event);

  bool isMissionLog() const { return mission_; }
  const std::optional<core::Pose2>& firstTruth() const { return first_truth_; }
  const std::optional<core::CameraModel>& forwardCamera() const { return forward_camera_; }
  // Problems met while reading (a mission log's damaged records), for the notes.
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  struct Source;
  std::shared_ptr<Source> source_;
  bool mission_ = false;
  std::optional<core::Pose2> first_truth_;
  std::optional<core::CameraModel> forward_camera_;
  std::vector<std::string> problems_;
};

}  // namespace tankside::cli
