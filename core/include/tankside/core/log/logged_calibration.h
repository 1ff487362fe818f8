#pragma once
// A camera's calibration as a mission log carries it (foxglove.CameraCalibration on
// /forward_camera/calibration or /downward_camera/calibration), as a CameraModel.

#include <optional>
#include <string>
#include <vector>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/log/mcap_reader.h"

namespace tankside::core::log {

// The first calibration on `topic` that makes a usable plumb_bob camera. Messages that do
// not decode or do not describe one are skipped, each with a line in `problems` naming its
// file offset and why. nullopt when the log has none.
std::optional<CameraModel> readLoggedCalibration(const McapReader& reader, const std::string& topic,
                                                 std::vector<std::string>* problems);

}  // namespace tankside::core::log
