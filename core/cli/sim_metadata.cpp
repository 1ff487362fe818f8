#include "sim_metadata.h"

#include "tankside/core/params/parameter_spec.h"

namespace tankside::cli {

foxglove::CameraCalibration calibration(const std::string& frame_id, int width, int height, double fx,
                                       double fy, double cx, double cy, const std::vector<double>& d) {
  foxglove::CameraCalibration c;
  c.set_frame_id(frame_id);
  c.set_width(static_cast<std::uint32_t>(width));
  c.set_height(static_cast<std::uint32_t>(height));
  c.set_distortion_model("plumb_bob");
  for (const double v : d) c.add_d(v);
  for (const double v : {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0}) c.add_k(v);
  for (const double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) c.add_r(v);
  for (const double v : {fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0}) c.add_p(v);
  return c;
}

core::log::MissionMetadata missionMetadata(const core::Scenario& scenario, const core::SimOptions& options,
                                           const core::ParameterRegistry& registry) {
  core::log::MissionMetadata m;
  m.vehicle["name"] = "simulated vehicle";
  m.vehicle["scenario"] = scenario.name;
  m.vehicle["seed"] = std::to_string(options.seed);
  m.vehicle["laser_baseline_m"] = std::to_string(options.forward.laser.baseline_m);
  m.vehicle["downward_metres_per_pixel"] = std::to_string(options.downward.metresPerPixel());
  const auto& k = options.forward.intrinsics;
  const auto& d = options.forward.distortion;
  m.calibrations.push_back(calibration("forward_camera", k.width_px, k.height_px, k.fx_px, k.fy_px, k.cx_px,
                                       k.cy_px, {d.k1, d.k2, d.p1, d.p2, d.k3}));
  const auto& w = options.downward;
  m.calibrations.push_back(calibration("downward_camera", w.width_px, w.height_px, w.focal_px, w.focal_px,
                                       (w.width_px - 1) / 2.0, (w.height_px - 1) / 2.0, {0.0, 0.0, 0.0, 0.0, 0.0}));
  for (const auto& [name, value] : registry.values()) m.parameters[name] = core::formatParameterValue(value);
  m.tank_name = scenario.name;
  m.tank_outline_m.push_back(scenario.walls_m);
  for (const auto& pillar : scenario.pillars_m) m.tank_outline_m.emplace_back(pillar.begin(), pillar.end());
  return m;
}

}  // namespace tankside::cli
