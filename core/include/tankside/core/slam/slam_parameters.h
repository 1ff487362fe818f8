#pragma once
// Parameters of localisation and mapping: `slam.*` (which filter, how the compass is used,
// default sighting noise), `motion.*` (odometry noise), `ekf.*` (association and landmark
// lifecycle of the EKF).

#include <string>

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/slam/ekf_slam.h"
#include "tankside/core/slam/motion_model.h"

namespace tankside::core {

enum class CompassUse { kMeasurement, kControl };

struct SlamRunOptions {
  std::string filter = "ekf";  // ekf | fastslam | deadreckon
  CompassUse compass_use = CompassUse::kMeasurement;
  double compass_sigma_rad = 0.01745;     // 1 degree
  double range_sigma_m = 0.10;            // sighting noise where the source gives none
  double range_sigma_per_m = 0.02;        // ... growing with range
  double bearing_sigma_rad = 0.02618;     // 1.5 degrees
  double initial_position_sigma_m = 1e-3; // of the start pose
  double initial_heading_sigma_rad = 1e-3;
  OdometryNoise odometry;
  EkfSlamOptions ekf;

  void check() const;
};

void defineSlamParameters(ParameterRegistry& registry);
// Throws ParameterError / std::invalid_argument naming a refused value.
SlamRunOptions slamRunOptionsFrom(const ParameterRegistry& registry);

// Registers `<prefix>.association`, `<prefix>.gate_m`, ... for one filter's association.
void defineAssociationParameters(ParameterRegistry& registry, const std::string& prefix);
AssociationOptions associationOptionsFrom(const ParameterRegistry& registry, const std::string& prefix);

}  // namespace tankside::core
