#pragma once
// What a simulated vehicle says about itself: its cameras' calibrations and the metadata of a
// mission log of it. Shared by `sim --out` and `vehicle --sim`.

#include <string>

#include "foxglove/CameraCalibration.pb.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/sim_options.h"

namespace tankside::cli {

// A plumb_bob calibration with identity rectification.
foxglove::CameraCalibration calibration(const std::string& frame_id, int width, int height, double fx,
                                       double fy, double cx, double cy, const std::vector<double>& d);

// Vehicle description, both cameras' calibrations and the parameter set.
core::log::MissionMetadata missionMetadata(const core::Scenario& scenario, const core::SimOptions& options,
                                           const core::ParameterRegistry& registry);

}  // namespace tankside::cli
