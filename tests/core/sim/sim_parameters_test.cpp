#include "tankside/core/sim/sim_parameters.h"

#include <gtest/gtest.h>

#include "tankside/core/model/angle.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::core {
namespace {

TEST(SimParameters, DefaultsReproduceThePaperSetup) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const SimOptions options = simOptionsFrom(registry);
  EXPECT_DOUBLE_EQ(options.forward.laser.baseline_m, 0.10);
  EXPECT_EQ(options.forward.intrinsics.width_px, 640);
  EXPECT_EQ(options.forward.intrinsics.height_px, 480);
  EXPECT_DOUBLE_EQ(options.forward.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(options.downward.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(options.compass.rate_hz, 20.0);
  EXPECT_NEAR(options.compass.noise_sigma_rad, degreesToRadians(1.0), 1e-15);
  EXPECT_DOUBLE_EQ(options.truth_rate_hz, 100.0);
  EXPECT_EQ(options.control, SimControl::kRoute);
  EXPECT_NE(options.forward.distortion.k1, 0.0) << "the rangefinder must undistort";
}

TEST(SimParameters, EverySettingIsReachableByName) {
  ParameterRegistry registry;
  defineSimParameters(registry);
  registry.applyAssignment("sim.laser.baseline_m=0.12");
  registry.applyAssignment("sim.forward.k1=-0.1");
  registry.applyAssignment("sim.vehicle.current_y_mps=0.01");
  registry.applyAssignment("sim.control=pilot");
  registry.applyAssignment("sim.seed=99");
  registry.applyAssignment("sim.downward.motion_blur=true");
  const SimOptions options = simOptionsFrom(registry);
  EXPECT_DOUBLE_EQ(options.forward.laser.baseline_m, 0.12);
  EXPECT_DOUBLE_EQ(options.forward.distortion.k1, -0.1);
  EXPECT_DOUBLE_EQ(options.vehicle.current_mps.y(), 0.01);
  EXPECT_EQ(options.control, SimControl::kPilot);
  EXPECT_EQ(options.seed, 99u);
  EXPECT_TRUE(options.downward.motion_blur);
  for (const auto& name : registry.names()) EXPECT_EQ(name.rfind("sim.", 0), 0u) << name;
  EXPECT_GT(registry.names().size(), 60u);
}

TEST(SimParameters, RefusesOutOfRangeValuesAndBadCombinations) {
  ParameterRegistry registry;
  defineSimParameters(registry);
  EXPECT_THROW(registry.applyAssignment("sim.laser.baseline_m=0"), ParameterError);
  registry.applyAssignment("sim.forward.height_above_floor_m=2");
  registry.applyAssignment("sim.water.depth_m=1");
  EXPECT_THROW(simOptionsFrom(registry), std::invalid_argument);
}

TEST(SimParameters, RealismCleanOverridesEveryEffectAndKeepsTheRest) {
  ParameterRegistry registry;
  defineSimParameters(registry);
  registry.applyAssignment("sim.compass.hard_iron_rad=0.2");
  registry.applyAssignment("sim.motion.pitch_sigma_rad=0.1");
  registry.applyAssignment("sim.laser.baseline_m=0.12");
  registry.applyAssignment("sim.water.attenuation_per_m=0.5");
  const SimOptions real = simOptionsFrom(registry);
  EXPECT_DOUBLE_EQ(real.compass.hard_iron_rad, 0.2);
  EXPECT_DOUBLE_EQ(real.disturbance.pitch_sigma_rad, 0.1);
  EXPECT_DOUBLE_EQ(real.downward.attenuation_per_m, 0.5) << "one water for both cameras";
  registry.applyAssignment("sim.realism=clean");
  const SimOptions clean = simOptionsFrom(registry);
  EXPECT_EQ(clean.compass.hard_iron_rad, 0.0);
  EXPECT_EQ(clean.disturbance.pitch_sigma_rad, 0.0);
  EXPECT_EQ(clean.downward.attenuation_per_m, 0.0);
  EXPECT_DOUBLE_EQ(clean.forward.attenuation_per_m, 0.5);
  EXPECT_DOUBLE_EQ(clean.forward.laser.baseline_m, 0.12);
  EXPECT_THROW(registry.applyAssignment("sim.realism=dirty"), ParameterError);
}

TEST(SimParameters, DefaultsAreTheRealPresetAndMatchSimOptions) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  EXPECT_EQ(registry.text("sim.realism"), "real");
  const SimOptions options = simOptionsFrom(registry);
  const SimOptions defaults;
  EXPECT_EQ(options.compass.hard_iron_rad, defaults.compass.hard_iron_rad);
  EXPECT_EQ(options.disturbance.altitude_drift_sigma_m, defaults.disturbance.altitude_drift_sigma_m);
  EXPECT_EQ(options.downward.marine_snow_per_frame, defaults.downward.marine_snow_per_frame);
  EXPECT_EQ(options.floor.pattern, FloorPattern::kScenario);
  EXPECT_EQ(options.timing_jitter_s, defaults.timing_jitter_s);
}

}  // namespace
}  // namespace tankside::core
