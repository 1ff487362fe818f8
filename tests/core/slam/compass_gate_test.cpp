#include "tankside/core/slam/compass_gate.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "tankside/core/model/angle.h"
#include "tankside/core/slam/data_association.h"

namespace tankside::core {
namespace {

TEST(CompassGate, AWindowOfNoisyReadingsBecomesOneMeasurementOfTheirMean) {
  CompassGate gate(1.0, 0.99);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.0175);
  const double truth = 0.6;
  double sum = 0.0;
  std::optional<HeadingFix> fix;
  int readings = 0;
  for (int k = 0; !fix; ++k) {
    const double reading = truth + noise(rng);
    sum += reading;
    ++readings;
    // The estimate sits at the truth, certain to 2 mrad.
    fix = gate.add(0.05 * k, reading, 0.0175, truth, 4e-6);
    ASSERT_LE(readings, 21) << "a 1 s window at 20 Hz closes on its 21st reading";
  }
  EXPECT_EQ(fix->readings, 21u);
  EXPECT_NEAR(fix->heading_rad, sum / readings, 1e-12);
  EXPECT_NEAR(fix->sigma_rad, 0.0175 / std::sqrt(21.0), 1e-12);
  EXPECT_EQ(gate.refusedReadings(), 0u);
}

TEST(CompassGate, ADisturbanceThatHoldsIsRefusedAndCounted) {
  // 0.045 rad (2.6 sigma of one reading) on every reading: one by one most would pass the
  // gate, their 5 s mean does not.
  CompassGate gate(5.0, 0.99);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.0175);
  std::size_t fixes = 0;
  for (int k = 0; k <= 201; ++k) {
    if (gate.add(0.05 * k, 1.0 + 0.045 + noise(rng), 0.0175, 1.0, 1e-5)) ++fixes;
  }
  EXPECT_EQ(fixes, 0u);
  EXPECT_EQ(gate.refusedWindows(), 2u);  // 0 to 5 s and 5.05 to 10.05 s, 101 readings each
  EXPECT_EQ(gate.refusedReadings(), 202u);

  // One at a time, about half of the same readings pass.
  CompassGate single(0.0, 0.99);
  for (int k = 0; k <= 201; ++k) single.add(0.05 * k, 1.0 + 0.045 + noise(rng), 0.0175, 1.0, 1e-5);
  EXPECT_LT(single.refusedReadings(), 150u);
  EXPECT_GT(single.refusedReadings(), 50u);
}

TEST(CompassGate, ASharedErrorWidensTheGateAndTheMeasurement) {
  // The same disturbance is inside the gate of a compass said to share 2 degrees of error in
  // a window, and that measurement is believed only to about those 2 degrees.
  CompassGate gate(5.0, 0.99, 0.035);
  std::optional<HeadingFix> fix;
  for (int k = 0; !fix && k <= 200; ++k) fix = gate.add(0.05 * k, 1.045, 0.0175, 1.0, 1e-5);
  ASSERT_TRUE(fix.has_value());
  EXPECT_NEAR(fix->heading_rad, 1.045, 1e-12);
  EXPECT_GT(fix->sigma_rad, 0.035);
  EXPECT_LT(fix->sigma_rad, 0.036);
}

TEST(CompassGate, InnovationsWrapAcrossThePiSeam) {
  CompassGate gate(0.0, 0.99);
  const auto fix = gate.add(0.0, -kPi + 0.01, 0.02, kPi - 0.01, 1e-4);
  ASSERT_TRUE(fix.has_value()) << "0.02 rad apart, not 2 pi";
  EXPECT_NEAR(wrapAngle(fix->heading_rad - (-kPi + 0.01)), 0.0, 1e-12);
}

TEST(CompassGate, RefusesBadSettingsAndReadings) {
  EXPECT_THROW(CompassGate(-1.0, 0.99), std::invalid_argument);
  EXPECT_THROW(CompassGate(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CompassGate(1.0, 0.3), std::invalid_argument);
  EXPECT_THROW(CompassGate(1.0, 0.99, -0.1), std::invalid_argument);
  CompassGate gate(1.0, 0.99);
  EXPECT_THROW(gate.add(0.0, std::nan(""), 0.01, 0.0, 1e-4), std::invalid_argument);
  EXPECT_THROW(gate.add(0.0, 0.0, 0.0, 0.0, 1e-4), std::invalid_argument);
}

TEST(CompassGate, ASharedErrorThatOutlastsTheWindowIsToldOncePerItsDuration) {
  // 2 degrees shared for 30 s, 5 s windows: each window carries six times the shared
  // variance, so the six windows of 30 s together are worth one shared-error measurement.
  CompassGate gate(5.0, 0.99, 0.035, 30.0);
  std::vector<HeadingFix> fixes;
  for (int k = 0; k <= 400; ++k) {
    if (auto fix = gate.add(0.05 * k, 1.0, 0.0175, 1.0, 1e-2)) fixes.push_back(*fix);
  }
  ASSERT_GE(fixes.size(), 3u);
  // The first window counts once; the next ones run from the previous window's last reading
  // (5.05 s: a reading every 50 ms).
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const double n = static_cast<double>(fixes[i].readings);
    const double repeats = i == 0 ? 1.0 : 30.0 / 5.05;
    const double expected = std::sqrt(0.0175 * 0.0175 / n + 0.035 * 0.035 * repeats);
    EXPECT_NEAR(fixes[i].sigma_rad, expected, 1e-3 * expected) << i;
  }
  // Six windows together: about the shared 2 degrees, not 2 / sqrt(6).
  EXPECT_NEAR(fixes[1].sigma_rad / std::sqrt(6.0), 0.035, 0.002);
  // The gate tests the shared error as it is: 4 sigma of it is refused (while a disturbance
  // can hold it: see the next test).
  CompassGate strict(5.0, 0.99, 0.035, 30.0);
  std::optional<HeadingFix> refused;
  for (int k = 0; k <= 100; ++k) refused = strict.add(0.05 * k, 1.14, 0.0175, 1.0, 1e-6);
  EXPECT_FALSE(refused.has_value());
  EXPECT_EQ(strict.refusedWindows(), 1u);
  EXPECT_THROW(CompassGate(5.0, 0.99, 0.035, -1.0), std::invalid_argument);
}

TEST(CompassGate, RefusedForLongerThanTheSharedErrorHoldsTheWindowIsTakenWithTheFilterWidened) {
  // 0.3 rad off an estimate believed to 0.02 rad, 5 s windows, a shared error of 0.035 rad
  // holding 30 s: refused while a disturbance may explain it, then taken, with the factor that
  // puts the mean at the gate's edge.
  CompassGate gate(5.0, 0.99, 0.035, 30.0);
  std::optional<HeadingFix> fix;
  std::optional<double> taken_at_s;
  for (int k = 0; k <= 1000 && !taken_at_s; ++k) {
    fix = gate.add(0.05 * k, 1.3, 0.0175, 1.0, 4e-4);
    if (fix) taken_at_s = 0.05 * k;
  }
  ASSERT_TRUE(taken_at_s.has_value());
  // Windows close at 5, 10.05, 15.1, 20.15 and 25.2 s, refused; the one closing at 30.25 s
  // is the first to end more than 30 s after the run of refusals began.
  EXPECT_NEAR(*taken_at_s, 30.25, 1e-9);
  EXPECT_EQ(gate.refusedWindows(), 5u);
  EXPECT_EQ(gate.recoveries(), 1u);
  const double gate_nis = chiSquareQuantile(0.99, 1);
  const double mean_variance = 0.0175 * 0.0175 / static_cast<double>(fix->readings) + 0.035 * 0.035;
  EXPECT_NEAR(fix->widen_pose_factor * 4e-4 + mean_variance, 0.09 / gate_nis, 1e-9);
  EXPECT_NEAR(fix->heading_rad, 1.3, 1e-9);
  // A window inside the gate ends a run: a disturbance of 25 s, then 10 s of agreement, then
  // 25 s more, is refused in every window of its two spells (5 and 4) and none is taken.
  CompassGate spells(5.0, 0.99, 0.035, 30.0);
  for (int k = 0; k <= 1200; ++k) {
    const double t = 0.05 * k;
    spells.add(t, t < 25.0 || t >= 35.0 ? 1.3 : 1.0, 0.0175, 1.0, 4e-4);
  }
  EXPECT_EQ(spells.refusedWindows(), 9u);
  EXPECT_EQ(spells.recoveries(), 0u);
}

}  // namespace
}  // namespace tankside::core
