#include "tankside/core/sim/sim_parameters.h"

#include <functional>
#include <string>
#include <vector>

#include "tankside/core/model/angle.h"

namespace tankside::core {

namespace {

// One parameter: its spec (default taken from SimOptions{}) and how it lands in the options.
struct SimParameter {
  ParameterSpec spec;
  std::function<void(SimOptions&, const ParameterRegistry&)> read;
};

class Table {
 public:
  template <typename Field>
  void real(const std::string& name, Field field, const std::string& unit, double low, double high,
            const std::string& description) {
    SimOptions defaults;
    entries_.push_back({ParameterSpec::real(name, field(defaults), unit, low, high, description),
                        [name, field](SimOptions& o, const ParameterRegistry& r) { field(o) = r.real(name); }});
  }
  template <typename Field>
  void integer(const std::string& name, Field field, const std::string& unit, double low,
               double high, const std::string& description) {
    SimOptions defaults;
    entries_.push_back(
        {ParameterSpec::integer(name, static_cast<std::int64_t>(field(defaults)), unit, low, high, description),
         [name, field](SimOptions& o, const ParameterRegistry& r) {
           field(o) = static_cast<std::remove_reference_t<decltype(field(o))>>(r.integer(name));
         }});
  }
  template <typename Field>
  void flag(const std::string& name, Field field, const std::string& description) {
    SimOptions defaults;
    entries_.push_back({ParameterSpec::flag(name, field(defaults), description),
                        [name, field](SimOptions& o, const ParameterRegistry& r) { field(o) = r.flag(name); }});
  }
  void add(SimParameter p) { entries_.push_back(std::move(p)); }
  const std::vector<SimParameter>& entries() const { return entries_; }

 private:
  std::vector<SimParameter> entries_;
};

#define SIM_FIELD(path) [](SimOptions& o) -> auto& { return o.path; }

const std::vector<SimParameter>& simParameters() {
  static const std::vector<SimParameter> kTable = [] {
    Table t;
    t.integer("sim.seed", SIM_FIELD(seed), "", 0, 9007199254740992.0,
              "random seed; the same seed gives the same trial, bit for bit");
    t.real("sim.duration_s", SIM_FIELD(duration_s), "s", 0, 1e6,
           "length of the trial; 0 uses the scenario's own duration");
    t.add({ParameterSpec::choice("sim.control", "route", {"route", "pilot"},
                                 "who drives: the scenario's waypoint route or the pilot's commands"),
           [](SimOptions& o, const ParameterRegistry& r) {
             o.control = r.text("sim.control") == "pilot" ? SimControl::kPilot : SimControl::kRoute;
           }});
    t.real("sim.cruise_speed_mps", SIM_FIELD(cruise_speed_mps), "m/s", 0, 5,
           "speed along the route; 0 uses the scenario's own");
    t.real("sim.truth_rate_hz", SIM_FIELD(truth_rate_hz), "Hz", 1, 1000, "ground-truth pose rate");
    t.real("sim.latency_s", SIM_FIELD(latency_s), "s", 0, 10, "receive stamp minus capture stamp");
    t.real("sim.pilot_timeout_s", SIM_FIELD(pilot_timeout_s), "s", 0.01, 60,
           "thrust stops when no pilot command arrived for this long");
    t.flag("sim.forward.enabled", SIM_FIELD(forward_enabled), "render the forward laser camera");
    t.flag("sim.downward.enabled", SIM_FIELD(downward_enabled), "render the downward camera");
    t.real("sim.timing_jitter_s", SIM_FIELD(timing_jitter_s), "s", 0, 0.05,
           "each camera frame and compass reading is sampled this far (1 sigma) from its stamp");
    t.real("sim.frame_drop_probability", SIM_FIELD(frame_drop_probability), "", 0, 0.9,
           "share of camera frames lost on the way (their sequence numbers are skipped)");

    t.real("sim.motion.altitude_oscillation_m", SIM_FIELD(disturbance.altitude_oscillation_m), "m", 0, 1, "amplitude of the depth controller's slow heave");
    t.real("sim.motion.altitude_period_s", SIM_FIELD(disturbance.altitude_period_s), "s", 0.1, 1e4, "period of the heave");
    t.real("sim.motion.altitude_drift_sigma_m", SIM_FIELD(disturbance.altitude_drift_sigma_m), "m", 0, 1, "slow drift of the altitude away from the calibrated height (1 sigma)");
    t.real("sim.motion.altitude_drift_time_s", SIM_FIELD(disturbance.altitude_drift_time_s), "s", 0.1, 1e5, "typical period of the altitude drift");
    t.real("sim.motion.pitch_sigma_rad", SIM_FIELD(disturbance.pitch_sigma_rad), "rad", 0, 0.5, "the vehicle's pitch (1 sigma)");
    t.real("sim.motion.roll_sigma_rad", SIM_FIELD(disturbance.roll_sigma_rad), "rad", 0, 0.5, "the vehicle's roll (1 sigma)");
    t.real("sim.motion.attitude_period_s", SIM_FIELD(disturbance.attitude_period_s), "s", 0.1, 1e4, "typical period of the pitch and roll");
    t.real("sim.motion.current_sigma_mps", SIM_FIELD(disturbance.current_sigma_mps), "m/s", 0, 1, "varying water current, each world axis (1 sigma), beside sim.vehicle.current_*");
    t.real("sim.motion.current_time_s", SIM_FIELD(disturbance.current_time_s), "s", 0.1, 1e5, "typical period of the current's changes");

    t.real("sim.vehicle.max_surge_mps", SIM_FIELD(vehicle.max_surge_mps), "m/s", 0.01, 5, "steady speed at full forward thrust");
    t.real("sim.vehicle.max_sway_mps", SIM_FIELD(vehicle.max_sway_mps), "m/s", 0.01, 5, "steady speed at full lateral thrust");
    t.real("sim.vehicle.max_yaw_rate_radps", SIM_FIELD(vehicle.max_yaw_rate_radps), "rad/s", 0.01, 10, "steady yaw rate at full turning thrust");
    t.real("sim.vehicle.response_time_s", SIM_FIELD(vehicle.response_time_s), "s", 0.01, 60, "first-order time constant of the thrust response (mass / drag)");
    t.real("sim.vehicle.hull_radius_m", SIM_FIELD(vehicle.hull_radius_m), "m", 0.01, 5, "the vehicle stops this close to a wall");
    t.real("sim.vehicle.current_x_mps", SIM_FIELD(vehicle.current_mps.x()), "m/s", -1, 1, "water current, world x");
    t.real("sim.vehicle.current_y_mps", SIM_FIELD(vehicle.current_mps.y()), "m/s", -1, 1, "water current, world y");
    t.real("sim.vehicle.sway_from_surge", SIM_FIELD(vehicle.sway_from_surge), "", -1, 1, "thruster asymmetry: sway per unit surge command (share of full sway)");
    t.real("sim.vehicle.yaw_from_surge", SIM_FIELD(vehicle.yaw_from_surge), "", -1, 1, "thruster asymmetry: yaw per unit surge command (share of full yaw rate)");

    t.real("sim.route.heading_gain_per_s", SIM_FIELD(route.heading_gain_per_s), "1/s", 0.01, 50, "commanded yaw rate per radian of heading error");
    t.real("sim.route.waypoint_tolerance_m", SIM_FIELD(route.waypoint_tolerance_m), "m", 0.01, 5, "a waypoint this close is reached");
    t.real("sim.route.slow_down_radius_m", SIM_FIELD(route.slow_down_radius_m), "m", 0.01, 10, "the vehicle slows down this close to the last waypoint");
    t.real("sim.route.turn_in_place_rad", SIM_FIELD(route.turn_in_place_rad), "rad", 0.01, kPi, "beyond this heading error the vehicle turns without moving on");

    t.real("sim.forward.rate_hz", SIM_FIELD(forward.rate_hz), "Hz", 0.1, 1000, "forward camera frame rate");
    t.integer("sim.forward.width_px", SIM_FIELD(forward.intrinsics.width_px), "px", 16, 8192, "forward image width");
    t.integer("sim.forward.height_px", SIM_FIELD(forward.intrinsics.height_px), "px", 16, 8192, "forward image height");
    t.real("sim.forward.fx_px", SIM_FIELD(forward.intrinsics.fx_px), "px", 1, 1e5, "forward camera focal length, x");
    t.real("sim.forward.fy_px", SIM_FIELD(forward.intrinsics.fy_px), "px", 1, 1e5, "forward camera focal length, y");
    t.real("sim.forward.cx_px", SIM_FIELD(forward.intrinsics.cx_px), "px", -1e4, 1e4, "forward camera principal point, x");
    t.real("sim.forward.cy_px", SIM_FIELD(forward.intrinsics.cy_px), "px", -1e4, 1e4, "forward camera principal point, y");
    t.real("sim.forward.k1", SIM_FIELD(forward.distortion.k1), "", -2, 2, "radial distortion k1 (plumb_bob)");
    t.real("sim.forward.k2", SIM_FIELD(forward.distortion.k2), "", -2, 2, "radial distortion k2 (plumb_bob)");
    t.real("sim.forward.p1", SIM_FIELD(forward.distortion.p1), "", -0.5, 0.5, "tangential distortion p1 (plumb_bob)");
    t.real("sim.forward.p2", SIM_FIELD(forward.distortion.p2), "", -0.5, 0.5, "tangential distortion p2 (plumb_bob)");
    t.real("sim.forward.k3", SIM_FIELD(forward.distortion.k3), "", -2, 2, "radial distortion k3 (plumb_bob)");
    t.real("sim.forward.offset_x_m", SIM_FIELD(forward.offset_x_m), "m", -5, 5, "camera position ahead of the body origin");
    t.real("sim.forward.offset_y_m", SIM_FIELD(forward.offset_y_m), "m", -5, 5, "camera position left of the body origin");
    t.real("sim.forward.yaw_offset_rad", SIM_FIELD(forward.yaw_offset_rad), "rad", -kPi, kPi, "optical axis turned from body +x, counter-clockwise");
    t.real("sim.forward.height_above_floor_m", SIM_FIELD(forward.height_above_floor_m), "m", 0, 10, "optical axis above the floor");
    t.real("sim.forward.ambient_dn", SIM_FIELD(forward.ambient_dn), "DN", 0, 255, "ambient light: a mid-grey wall near the surface");
    t.real("sim.forward.noise_sigma_dn", SIM_FIELD(forward.noise_sigma_dn), "DN", 0, 50, "sensor noise per pixel and channel");
    t.real("sim.forward.glint_rate_hz", SIM_FIELD(forward.glint_rate_hz), "Hz", 0, 1000, "specular glints on the laser lines per second");
    t.real("sim.forward.wall_contrast", SIM_FIELD(forward.wall_contrast), "", 0, 2, "texture contrast of the tank walls; 0 paints them plain");
    t.real("sim.forward.surface_brightness", SIM_FIELD(forward.surface_brightness), "", 0, 20, "the water surface seen from below, relative to a wall near it");
    t.real("sim.forward.caustics", SIM_FIELD(forward.caustics), "", 0, 5, "strength of the moving caustic light on walls and floor; 0 for none");
    t.real("sim.forward.caustics_cell_m", SIM_FIELD(forward.caustics_cell_m), "m", 0.01, 5, "size of one cell of the caustic network");
    t.integer("sim.forward.green_distractors", SIM_FIELD(forward.green_distractors), "", 0, 1000, "green patches and stripes painted on the walls");
    t.real("sim.water.backscatter", SIM_FIELD(forward.backscatter), "", 0, 5, "veiling light: the water's own blue-green glow; 0 in air");
    t.real("sim.water.depth_m", SIM_FIELD(forward.water_depth_m), "m", 0.01, 20, "water depth: the walls end at the surface");
    // One water for both cameras: the downward camera's light path takes the same attenuation.
    t.add({ParameterSpec::real("sim.water.attenuation_per_m", SimOptions{}.forward.attenuation_per_m, "1/m", 0, 20,
                               "turbidity: beam attenuation of green light (both cameras)"),
           [](SimOptions& o, const ParameterRegistry& r) {
             o.forward.attenuation_per_m = r.real("sim.water.attenuation_per_m");
             o.downward.attenuation_per_m = o.forward.attenuation_per_m;
           }});

    t.real("sim.laser.baseline_m", SIM_FIELD(forward.laser.baseline_m), "m", 0.005, 2, "distance between the two laser planes (the truth, not the estimator's belief)");
    t.real("sim.laser.centre_offset_m", SIM_FIELD(forward.laser.centre_offset_m), "m", -1, 1, "midpoint of the laser planes above the optical axis");
    t.real("sim.laser.fan_angle_rad", SIM_FIELD(forward.laser.fan_angle_rad), "rad", 0.01, kPi, "fan angle of the line generators");
    t.real("sim.laser.peak_dn_at_1m", SIM_FIELD(forward.laser.peak_dn_at_1m), "DN", 0, 1e5, "line peak on a mid-grey wall 1 m away; above 255 saturates");
    t.real("sim.laser.min_sigma_px", SIM_FIELD(forward.laser.min_sigma_px), "px", 0.2, 20, "line profile sigma near the camera");
    t.real("sim.laser.widening_px_per_m", SIM_FIELD(forward.laser.widening_px_per_m), "px/m", 0, 20, "growth of the line sigma with distance (scattering)");
    t.real("sim.laser.lower_power_ratio", SIM_FIELD(forward.laser.lower_power_ratio), "", 0, 10, "power of the lower laser relative to the upper one");
    t.real("sim.laser.max_range_m", SIM_FIELD(forward.laser.max_range_m), "m", 0.05, 100, "no line is seen beyond this distance");
    t.real("sim.laser.upper_pitch_rad", SIM_FIELD(forward.laser.upper_pitch_rad), "rad", -0.2, 0.2, "mounting error: pitch of the upper plane against the calibration");
    t.real("sim.laser.lower_pitch_rad", SIM_FIELD(forward.laser.lower_pitch_rad), "rad", -0.2, 0.2, "mounting error: pitch of the lower plane");
    t.real("sim.laser.upper_roll_rad", SIM_FIELD(forward.laser.upper_roll_rad), "rad", -0.2, 0.2, "mounting error: roll of the upper plane");
    t.real("sim.laser.lower_roll_rad", SIM_FIELD(forward.laser.lower_roll_rad), "rad", -0.2, 0.2, "mounting error: roll of the lower plane");

    t.real("sim.downward.rate_hz", SIM_FIELD(downward.rate_hz), "Hz", 0.1, 1000, "downward camera frame rate");
    t.integer("sim.downward.width_px", SIM_FIELD(downward.width_px), "px", 8, 8192, "downward image width");
    t.integer("sim.downward.height_px", SIM_FIELD(downward.height_px), "px", 8, 8192, "downward image height");
    t.real("sim.downward.focal_px", SIM_FIELD(downward.focal_px), "px", 1, 1e5, "downward camera focal length");
    t.real("sim.downward.height_above_floor_m", SIM_FIELD(downward.height_above_floor_m), "m", 0.01, 10, "downward camera height; metres per pixel = height / focal");
    t.real("sim.downward.offset_x_m", SIM_FIELD(downward.offset_x_m), "m", -5, 5, "camera position ahead of the body origin");
    t.real("sim.downward.offset_y_m", SIM_FIELD(downward.offset_y_m), "m", -5, 5, "camera position left of the body origin");
    t.real("sim.downward.brightness", SIM_FIELD(downward.brightness), "", 0, 4, "gain of the floor light");
    t.real("sim.downward.vignetting", SIM_FIELD(downward.vignetting), "", 0, 0.95, "relative darkening in the image corners");
    t.real("sim.downward.noise_sigma_dn", SIM_FIELD(downward.noise_sigma_dn), "DN", 0, 50, "sensor noise per pixel and channel");
    t.flag("sim.downward.motion_blur", SIM_FIELD(downward.motion_blur), "blur frames along the motion during the exposure");
    t.real("sim.downward.exposure_s", SIM_FIELD(downward.exposure_s), "s", 0, 1, "exposure time for the motion blur");
    t.real("sim.downward.backscatter_dn", SIM_FIELD(downward.backscatter_dn), "DN", 0, 255, "the lamp's light scattered back by the water, as the path becomes opaque");
    t.real("sim.downward.marine_snow_per_frame", SIM_FIELD(downward.marine_snow_per_frame), "", 0, 1000, "particles lit near the lens, on average per frame");
    t.real("sim.downward.flicker_sigma", SIM_FIELD(downward.flicker_sigma), "", 0, 0.5, "relative frame-to-frame change of the lamp's output (1 sigma)");
    t.flag("sim.downward.auto_exposure", SIM_FIELD(downward.auto_exposure), "the camera's gain follows the scene's mean brightness");
    t.real("sim.downward.auto_exposure_time_s", SIM_FIELD(downward.auto_exposure_time_s), "s", 0.001, 60, "time constant of the auto-exposure");

    t.real("sim.floor.texel_m", SIM_FIELD(floor.texel_m), "m", 0.0002, 0.05, "floor texture resolution");
    t.real("sim.floor.margin_m", SIM_FIELD(floor.margin_m), "m", 0, 10, "floor texture beyond the walls");
    t.real("sim.floor.mean_dn", SIM_FIELD(floor.mean_dn), "DN", 20, 235, "mean floor brightness");
    t.real("sim.floor.grain_dn", SIM_FIELD(floor.grain_dn), "DN", 0, 120, "amplitude of the concrete's fine grain");
    t.real("sim.floor.pits_per_m2", SIM_FIELD(floor.pits_per_m2), "1/m^2", 0, 1e6, "small dark pits per square metre");
    t.real("sim.floor.stains_per_m2", SIM_FIELD(floor.stains_per_m2), "1/m^2", 0, 100, "stains per square metre");
    t.real("sim.floor.smooth_fraction", SIM_FIELD(floor.smooth_fraction), "", 0, 1, "share of the floor that is smooth, low-texture concrete");
    t.real("sim.floor.max_megatexels", SIM_FIELD(floor.max_megatexels), "Mtexel", 1, 2000, "largest floor texture allowed (memory)");
    t.add({ParameterSpec::choice("sim.floor.pattern", "scenario", {"scenario", "concrete", "tiles"},
                                 "the floor: as the scenario says, poured concrete, or glazed tiles"),
           [](SimOptions& o, const ParameterRegistry& r) {
             const std::string v = r.text("sim.floor.pattern");
             o.floor.pattern = v == "tiles"      ? FloorPattern::kTiles
                               : v == "concrete" ? FloorPattern::kConcrete
                                                 : FloorPattern::kScenario;
           }});
    t.real("sim.floor.unevenness", SIM_FIELD(floor.unevenness), "", 0, 0.9, "relative brightness variation of the floor over about a metre");
    t.real("sim.floor.seam_spacing_m", SIM_FIELD(floor.seam_spacing_m), "m", 0, 100, "joints between concrete slabs, this far apart; 0 for none");
    t.real("sim.floor.seam_width_m", SIM_FIELD(floor.seam_width_m), "m", 0, 0.2, "width of a slab joint");
    t.real("sim.floor.tile_m", SIM_FIELD(floor.tile_m), "m", 0.02, 2, "side of a floor tile (tiled floors)");
    t.real("sim.floor.grout_m", SIM_FIELD(floor.grout_m), "m", 0, 0.05, "width of the grout between tiles");

    t.real("sim.compass.rate_hz", SIM_FIELD(compass.rate_hz), "Hz", 0.1, 1000, "compass rate");
    t.real("sim.compass.noise_sigma_rad", SIM_FIELD(compass.noise_sigma_rad), "rad", 0, 0.99, "white heading noise (1 degree by default)");
    t.real("sim.compass.bias_rad", SIM_FIELD(compass.bias_rad), "rad", -kPi, kPi, "constant heading bias");
    t.real("sim.compass.wall_disturbance_rad", SIM_FIELD(compass.wall_disturbance_rad), "rad", 0, 3, "magnetic disturbance amplitude at a wall; 0 disables it");
    t.real("sim.compass.disturbance_range_m", SIM_FIELD(compass.disturbance_range_m), "m", 0.01, 100, "how far from a wall the disturbance reaches (e-folding)");
    t.real("sim.compass.hard_iron_rad", SIM_FIELD(compass.hard_iron_rad), "rad", 0, 0.99, "deviation once per turn (hard iron): its amplitude");
    t.real("sim.compass.soft_iron_rad", SIM_FIELD(compass.soft_iron_rad), "rad", 0, 0.99, "deviation twice per turn (soft iron): its amplitude");
    t.real("sim.compass.bias_walk_sigma_rad", SIM_FIELD(compass.bias_walk_sigma_rad), "rad", 0, 0.99, "slowly wandering bias (1 sigma)");
    t.real("sim.compass.bias_walk_time_s", SIM_FIELD(compass.bias_walk_time_s), "s", 0.01, 1e5, "correlation time of the wandering bias");
    t.real("sim.compass.latency_s", SIM_FIELD(compass.latency_s), "s", 0, 1, "a reading describes the heading this long before its stamp");
    // Last, so that it overrides what the parameters above set.
    t.add({ParameterSpec::choice("sim.realism", "real", {"real", "clean"},
                                 "real: every sim.* effect as set; clean: the idealised sensors of earlier "
                                 "versions (no attitude, current, asymmetry, deviation, latency, jitter, drops, "
                                 "floor seams or unevenness, camera effects, laser misalignment)"),
           [](SimOptions& o, const ParameterRegistry& r) {
             if (r.text("sim.realism") == "clean") o.makeClean();
           }});
    return t.entries();
  }();
  return kTable;
}

#undef SIM_FIELD

}  // namespace

void defineSimParameters(ParameterRegistry& registry) {
  for (const SimParameter& p : simParameters()) registry.define(p.spec);
}

SimOptions simOptionsFrom(const ParameterRegistry& registry) {
  SimOptions options;
  for (const SimParameter& p : simParameters()) p.read(options, registry);
  options.check();
  return options;
}

}  // namespace tankside::core
