#include "tankside/core/sim/vehicle_disturbance.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

TEST(VehicleDisturbance, IsAFunctionOfTimeWithTheConfiguredSpread) {
  const VehicleDisturbanceOptions options;
  const VehicleDisturbance a(options, 4);
  const VehicleDisturbance b(options, 4);
  // Sampled in any order, the same seed gives the same values.
  EXPECT_EQ(a.attitudeAt(37.5).pitch_rad, b.attitudeAt(37.5).pitch_rad);
  EXPECT_EQ(a.attitudeAt(1.0).altitude_offset_m, b.attitudeAt(1.0).altitude_offset_m);
  EXPECT_EQ(a.currentAt(12.0), b.currentAt(12.0));

  // Over many hours the spread of each is close to its sigma (a sum of three sinusoids of
  // amplitude sigma * sqrt(2/3) has standard deviation sigma).
  double pitch2 = 0.0;
  double roll2 = 0.0;
  double current2 = 0.0;
  double largest_pitch = 0.0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i;
    const VehicleAttitude att = a.attitudeAt(t);
    pitch2 += att.pitch_rad * att.pitch_rad;
    roll2 += att.roll_rad * att.roll_rad;
    current2 += a.currentAt(t).squaredNorm() / 2.0;
    largest_pitch = std::max(largest_pitch, std::abs(att.pitch_rad));
  }
  EXPECT_NEAR(std::sqrt(pitch2 / n), options.pitch_sigma_rad, 0.1 * options.pitch_sigma_rad);
  EXPECT_NEAR(std::sqrt(roll2 / n), options.roll_sigma_rad, 0.1 * options.roll_sigma_rad);
  EXPECT_NEAR(std::sqrt(current2 / n), options.current_sigma_mps, 0.15 * options.current_sigma_mps);
  EXPECT_LE(largest_pitch, options.pitch_sigma_rad * 3.0 * std::sqrt(2.0 / 3.0) + 1e-12);
}

TEST(VehicleDisturbance, AltitudeHeavesAroundADriftingMean) {
  VehicleDisturbanceOptions options;
  options.altitude_drift_sigma_m = 0.0;
  options.altitude_oscillation_m = 0.01;
  options.altitude_period_s = 15.0;
  const VehicleDisturbance heave(options, 9);
  double low = 1.0;
  double high = -1.0;
  for (int i = 0; i < 1500; ++i) {
    const double dh = heave.attitudeAt(0.01 * i).altitude_offset_m;
    low = std::min(low, dh);
    high = std::max(high, dh);
    EXPECT_NEAR(heave.attitudeAt(0.01 * i + 15.0).altitude_offset_m, dh, 1e-12) << "one period later";
  }
  EXPECT_NEAR(low, -0.01, 1e-5);
  EXPECT_NEAR(high, 0.01, 1e-5);
}

TEST(VehicleDisturbance, CleanIsStillWaterAtTheCalibratedHeight) {
  VehicleDisturbanceOptions options;
  options.makeClean();
  const VehicleDisturbance none(options, 2);
  for (double t : {0.0, 3.3, 100.0}) {
    const VehicleAttitude att = none.attitudeAt(t);
    EXPECT_EQ(att.altitude_offset_m, 0.0);
    EXPECT_EQ(att.pitch_rad, 0.0);
    EXPECT_EQ(att.roll_rad, 0.0);
    EXPECT_EQ(none.currentAt(t), Eigen::Vector2d::Zero());
  }
}

TEST(VehicleDisturbance, RefusesBadOptions) {
  VehicleDisturbanceOptions options;
  options.pitch_sigma_rad = -0.1;
  EXPECT_THROW(VehicleDisturbance(options, 1), std::invalid_argument);
  options = {};
  options.altitude_period_s = 0.0;
  EXPECT_THROW(VehicleDisturbance(options, 1), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
