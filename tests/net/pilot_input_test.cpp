// The pilot's input shaping: deadband, expo, limits, the dead-man, stops and the send rate.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "tankside/core/params/parameter_registry.h"
#include "tankside/net/pilot_input.h"
#include "tankside/net/pilot_parameters.h"

namespace tankside::net {
namespace {

constexpr std::int64_t kMs = 1'000'000;

PilotInputOptions linear() {
  PilotInputOptions o;
  o.deadband = 0.1;
  o.expo = 0.0;
  o.max_surge = 0.8;
  o.max_sway = 0.4;
  o.max_yaw_rate = 0.5;
  o.send_rate_hz = 20.0;
  return o;
}

TEST(ShapeAxis, DeadbandThenRescaledThenExpo) {
  EXPECT_EQ(shapeAxis(0.05, 0.1, 0.0), 0.0);
  EXPECT_EQ(shapeAxis(-0.1, 0.1, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(shapeAxis(0.55, 0.1, 0.0), 0.5);  // (0.55 - 0.1) / 0.9
  EXPECT_DOUBLE_EQ(shapeAxis(-0.55, 0.1, 0.0), -0.5);
  EXPECT_DOUBLE_EQ(shapeAxis(1.0, 0.1, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(shapeAxis(1.0, 0.1, 1.0), 1.0);
  // u = 0.5: 0.7 * 0.5 + 0.3 * 0.125
  EXPECT_DOUBLE_EQ(shapeAxis(0.55, 0.1, 0.3), 0.3875);
  EXPECT_DOUBLE_EQ(shapeAxis(0.5, 0.0, 1.0), 0.125);
  EXPECT_DOUBLE_EQ(shapeAxis(3.0, 0.0, 0.0), 1.0);  // clamped
  EXPECT_EQ(shapeAxis(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), 0.0);
  EXPECT_EQ(shapeAxis(std::numeric_limits<double>::infinity(), 0.0, 0.0), 0.0);
}

TEST(PilotInput, NothingMovesWithoutTheEnableHeld) {
  PilotInput input(linear());
  input.setAxes(PilotSource::kKeyboard, {1.0, 0.0, 0.0});
  EXPECT_FALSE(input.active());
  EXPECT_EQ(input.command().surge, 0.0);
  input.setEnableHeld(PilotSource::kKeyboard, true);
  EXPECT_TRUE(input.active());
  EXPECT_DOUBLE_EQ(input.command().surge, 0.8);  // the limit at full deflection
  input.setAxes(PilotSource::kKeyboard, {-1.0, 1.0, -1.0});
  EXPECT_DOUBLE_EQ(input.command().surge, -0.8);
  EXPECT_DOUBLE_EQ(input.command().sway, 0.4);
  EXPECT_DOUBLE_EQ(input.command().yaw_rate, -0.5);
}

TEST(PilotInput, KeyboardAndGamepadAddUpClampedPerAxis) {
  PilotInput input(linear());
  input.setEnableHeld(PilotSource::kGamepad, true);
  input.setAxes(PilotSource::kGamepad, {0.55, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(input.command().surge, 0.5 * 0.8);
  input.setAxes(PilotSource::kKeyboard, {1.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(input.command().surge, 0.8);  // 1.55 clamped to 1
  input.setAxes(PilotSource::kKeyboard, {-1.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(input.command().surge, -(0.45 - 0.1) / 0.9 * 0.8);  // 0.55 - 1
}

TEST(PilotInput, SendsAtTheFixedRate) {
  PilotInput input(linear());
  input.setEnableHeld(PilotSource::kKeyboard, true);
  input.setAxes(PilotSource::kKeyboard, {1.0, 0.0, 0.0});
  const std::int64_t t0 = 1000 * kMs;
  auto first = input.poll(t0);
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->immediate);
  EXPECT_DOUBLE_EQ(first->set_point.surge, 0.8);
  EXPECT_FALSE(input.poll(t0 + 10 * kMs));
  EXPECT_FALSE(input.poll(t0 + 49 * kMs));
  ASSERT_TRUE(input.poll(t0 + 50 * kMs));
  // A poll 7 ms late keeps the schedule: the next send is due at t0 + 150 ms.
  ASSERT_TRUE(input.poll(t0 + 107 * kMs));
  EXPECT_FALSE(input.poll(t0 + 149 * kMs));
  ASSERT_TRUE(input.poll(t0 + 150 * kMs));
  // Over one second of 1 ms polls: exactly 20 sends.
  int sends = 0;
  for (std::int64_t t = t0 + 151 * kMs; t < t0 + 1151 * kMs; t += kMs) sends += input.poll(t) ? 1 : 0;
  EXPECT_EQ(sends, 20);
}

TEST(PilotInput, EachStopSendsZeroAtOnceAndHoldsItUntilTheEnableIsPressedAgain) {
  for (const PilotStop reason : {PilotStop::kStopKey, PilotStop::kRoleLost}) {
    PilotInput input(linear());
    input.setEnableHeld(PilotSource::kKeyboard, true);
    input.setAxes(PilotSource::kKeyboard, {1.0, 0.0, 1.0});
    ASSERT_TRUE(input.poll(0));
    input.stop(reason);
    const auto zero = input.poll(1 * kMs);  // well before the next period
    ASSERT_TRUE(zero);
    EXPECT_TRUE(zero->immediate);
    EXPECT_EQ(zero->set_point.surge, 0.0);
    EXPECT_EQ(zero->set_point.yaw_rate, 0.0);
    EXPECT_EQ(input.lastStop(), reason);
    EXPECT_FALSE(input.active());
    // Still zero at the rate, keys and enable still held.
    const auto later = input.poll(60 * kMs);
    ASSERT_TRUE(later);
    EXPECT_FALSE(later->immediate);
    EXPECT_EQ(later->set_point.surge, 0.0);
    // Released and pressed again: moving again.
    input.setEnableHeld(PilotSource::kKeyboard, false);
    input.setEnableHeld(PilotSource::kKeyboard, true);
    EXPECT_TRUE(input.active());
    EXPECT_DOUBLE_EQ(input.command().surge, 0.8);
    EXPECT_EQ(input.lastStop(), PilotStop::kNone);
  }
}

TEST(PilotInput, FocusLossReleasesTheKeysAndStops) {
  PilotInput input(linear());
  input.setEnableHeld(PilotSource::kKeyboard, true);
  input.setAxes(PilotSource::kKeyboard, {1.0, 0.0, 0.0});
  ASSERT_TRUE(input.poll(0));
  input.focusLost();
  const auto zero = input.poll(2 * kMs);
  ASSERT_TRUE(zero);
  EXPECT_TRUE(zero->immediate);
  EXPECT_EQ(zero->set_point.surge, 0.0);
  EXPECT_EQ(input.lastStop(), PilotStop::kFocusLost);
  EXPECT_FALSE(input.enableHeld());
  // Back in focus, the enable pressed again: the old key is not remembered.
  input.setEnableHeld(PilotSource::kKeyboard, true);
  EXPECT_EQ(input.command().surge, 0.0);
}

TEST(PilotInput, GamepadLossStopsEvenWithTheKeyboardEnableHeld) {
  PilotInput input(linear());
  input.setEnableHeld(PilotSource::kKeyboard, true);
  input.setEnableHeld(PilotSource::kGamepad, true);
  input.setAxes(PilotSource::kGamepad, {0.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(input.command().yaw_rate, 0.5);
  input.gamepadLost();
  EXPECT_FALSE(input.active());
  EXPECT_EQ(input.command().yaw_rate, 0.0);
  const auto zero = input.poll(0);
  ASSERT_TRUE(zero);
  EXPECT_TRUE(zero->immediate);
  EXPECT_EQ(input.lastStop(), PilotStop::kGamepadLost);
}

TEST(PilotInput, ReleasingTheEnableSendsZeroAtOnce) {
  PilotInput input(linear());
  input.setEnableHeld(PilotSource::kKeyboard, true);
  input.setAxes(PilotSource::kKeyboard, {0.0, 1.0, 0.0});
  ASSERT_TRUE(input.poll(0));
  input.setEnableHeld(PilotSource::kKeyboard, false);
  const auto zero = input.poll(3 * kMs);
  ASSERT_TRUE(zero);
  EXPECT_TRUE(zero->immediate);
  EXPECT_EQ(zero->set_point.sway, 0.0);
  EXPECT_EQ(input.lastStop(), PilotStop::kEnableReleased);
}

TEST(PilotInput, BadOptionsAreRefusedWithTheirName) {
  PilotInputOptions o;
  o.deadband = 0.5;
  EXPECT_THROW(PilotInput{o}, std::invalid_argument);
  PilotInput input;
  o = {};
  o.send_rate_hz = 0.0;
  try {
    input.setOptions(o);
    FAIL() << "a zero send rate was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("send_rate_hz"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(input.options().send_rate_hz, 20.0);  // unchanged
  o = {};
  o.max_surge = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(input.setOptions(o), std::invalid_argument);
}

TEST(PilotParameters, RegistryRangesGiveOptionsTheUnitAccepts) {
  core::ParameterRegistry registry;
  definePilotParameters(registry);
  registry.set("pilot.max_surge", 0.3);
  registry.set("pilot.send_rate_hz", 10.0);
  const PilotInputOptions o = pilotInputOptionsFrom(registry);
  EXPECT_DOUBLE_EQ(o.max_surge, 0.3);
  EXPECT_DOUBLE_EQ(o.send_rate_hz, 10.0);
  EXPECT_NO_THROW(o.check());
  EXPECT_THROW(registry.set("pilot.deadband", 0.5), core::ParameterError);
  EXPECT_THROW(registry.set("pilot.send_rate_hz", 1.0), core::ParameterError);
  // The registry's extremes are inside what the unit accepts.
  for (const char* name : {"pilot.deadband", "pilot.expo", "pilot.max_surge", "pilot.max_sway",
                           "pilot.max_yaw_rate", "pilot.send_rate_hz"}) {
    const core::ParameterSpec spec = registry.spec(name);
    for (const double v : {*spec.minimum, *spec.maximum}) {
      core::ParameterRegistry r;
      definePilotParameters(r);
      r.set(name, v);
      EXPECT_NO_THROW(pilotInputOptionsFrom(r).check()) << name << " = " << v;
    }
  }
}

}  // namespace
}  // namespace tankside::net
