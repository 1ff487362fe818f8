// The gamepad's path through the station's pilot, without a pad: GamepadInput's signals as a
// connected pad emits them (its sticks, the dead-man button, B, a disconnect) drive the
// command through the deadband, the expo and each axis's limit, and a disconnect or a stop
// zeroes it at once, until the enable is pressed afresh.
#include <QWidget>
#include <gtest/gtest.h>

#include "gamepad_input.h"
#include "pilot_controller.h"
#include "tankside/net/pilot_input.h"
#include "tankside/net/pilot_parameters.h"

namespace tankside::gui {
namespace {

TEST(PilotControllerTest, GamepadSticksAndEnableDriveTheCommandAndADisconnectStopsIt) {
  core::ParameterRegistry registry;
  net::definePilotParameters(registry);
  QWidget window;
  PilotController pilot(&window, registry, [] { return nullptr; });
  GamepadInput& pad = pilot.gamepad();
  const double deadband = registry.real("pilot.deadband");
  const double expo = registry.real("pilot.expo");

  // Sticks without the enable: nothing.
  emit pad.axesChanged(1.0, 0.0, 0.0);
  EXPECT_FALSE(pilot.input().active());
  EXPECT_EQ(pilot.input().command().surge, 0.0);

  // Enable held: full forward, half left, a yaw inside the deadband.
  emit pad.enableChanged(true);
  emit pad.axesChanged(1.0, 0.5, deadband / 2);
  ASSERT_TRUE(pilot.input().active());
  const net::SetPoint driven = pilot.input().command();
  EXPECT_DOUBLE_EQ(driven.surge, registry.real("pilot.max_surge"));
  EXPECT_DOUBLE_EQ(driven.sway, registry.real("pilot.max_sway") * net::shapeAxis(0.5, deadband, expo));
  EXPECT_GT(driven.sway, 0.0);
  EXPECT_LT(driven.sway, registry.real("pilot.max_sway") * 0.5);  // the expo softens half a stick
  EXPECT_EQ(driven.yaw_rate, 0.0);

  // The pad goes away while driving: zero at once, and it stays zero when it comes back
  // with its sticks still deflected, until the enable is pressed again.
  emit pad.connectedChanged(false);
  EXPECT_FALSE(pilot.input().active());
  EXPECT_EQ(pilot.input().command().surge, 0.0);
  emit pad.connectedChanged(true);
  emit pad.axesChanged(1.0, 0.0, 0.0);
  EXPECT_EQ(pilot.input().command().surge, 0.0);
  emit pad.enableChanged(true);
  EXPECT_DOUBLE_EQ(pilot.input().command().surge, registry.real("pilot.max_surge"));

  // B: stop, zero until the enable is pressed afresh.
  emit pad.stopPressed();
  EXPECT_EQ(pilot.input().command().surge, 0.0);
  EXPECT_EQ(pilot.input().lastStop(), net::PilotStop::kStopKey);
  emit pad.enableChanged(false);
  emit pad.enableChanged(true);
  EXPECT_DOUBLE_EQ(pilot.input().command().surge, registry.real("pilot.max_surge"));

  // Releasing the dead-man button stops it too.
  emit pad.enableChanged(false);
  EXPECT_FALSE(pilot.input().active());
  EXPECT_EQ(pilot.input().command().surge, 0.0);
}

}  // namespace
}  // namespace tankside::gui
