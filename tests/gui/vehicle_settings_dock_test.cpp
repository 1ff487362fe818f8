// The pilot dock's vehicle settings against a real simulated vehicle: the Lasers toggle turns
// the lasers off (the station's rangefinder then finds no valid segment) and on again, each
// answered by the vehicle in the dock; a setting the vehicle refuses shows its reason.
#include <filesystem>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <gtest/gtest.h>

#include "child_process.h"
#include "gui_test_support.h"
#include "light_sim_vehicle.h"
#include "live_vehicle_views.h"
#include "main_window.h"
#include "pilot_controller.h"
#include "pilot_dock.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/net/link_parameters.h"
#include "tankside/net/vehicle_link.h"
#include "test_output.h"

namespace tankside::gui {
namespace {

namespace fs = std::filesystem;
using tankside::testing::ChildProcess;
using testing::waitFor;

std::unique_ptr<ChildProcess> lightVehicle(int port, const fs::path& dir) {
  return testing::lightSimVehicle(port, dir, "vehicle");
}

// Valid segments of the rangefinder in the station's newest state.
std::size_t validSegments(StationController& station) {
  const core::StationStatePtr s = station.worker() != nullptr ? station.worker()->latest() : nullptr;
  return s && s->laser ? s->laser->validCount() : 0;
}

TEST(VehicleSettingsDock, LasersToggleReachesTheVehicleAndARefusalShowsItsReason) {
  const fs::path dir = tankside::testing::testOutputDirectory() / "gui_vehicle_settings";
  fs::remove_all(dir);
  fs::create_directories(dir);
  QTemporaryDir settings;
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  defineStationParameters(registry);
  net::defineLinkParameters(registry);
  core::Logger logger;
  const int port = tankside::testing::freePortPair();
  auto vehicle = lightVehicle(port, dir);
  MainWindow window(registry, logger, settings.filePath("layout.ini"));
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.connectVehicle(QString::fromStdString("127.0.0.1:" + std::to_string(port))));
  StationController& station = *window.controller();
  PilotDock& dock = *window.liveViews()->pilotDock();
  PilotController& pilot = *window.liveViews()->pilot();
  ASSERT_TRUE(waitFor([&] { return station.isLive() && validSegments(station) >= 10; }, 40000)) << vehicle->err();
  ASSERT_TRUE(waitFor([&] { return dock.lasersBox()->isEnabled(); }, 5000));

  // Lasers off: the vehicle applies it and the station's rangefinder loses every segment.
  dock.lasersBox()->click();  // the dock may sit behind another tab
  EXPECT_FALSE(dock.lasersBox()->isChecked());
  ASSERT_TRUE(waitFor([&] { return pilot.lastSettingAccepted() == true; }, 10000))
      << dock.settingText().toStdString();
  EXPECT_TRUE(dock.settingText().contains("lasers = off: applied by the vehicle")) << dock.settingText().toStdString();
  EXPECT_TRUE(waitFor([&] { return validSegments(station) == 0; }, 10000));
  dock.window()->grab().save(QString::fromStdString((dir / "lasers_off.png").string()));

  // On again: the segments come back.
  dock.lasersBox()->click();  // the dock may sit behind another tab
  ASSERT_TRUE(waitFor([&] { return pilot.lastSettingAccepted() == true && dock.settingText().contains("on:"); }, 10000))
      << dock.settingText().toStdString();
  EXPECT_TRUE(waitFor([&] { return validSegments(station) >= 10; }, 10000));

  // Another station pilots: this one's exposure is refused, and the dock says why.
  net::VehicleLinkOptions o;
  o.vehicle = {"127.0.0.1", static_cast<std::uint16_t>(port)};
  o.station_name = "other-pilot";
  net::VehicleLink other(o);
  other.start();
  ASSERT_TRUE(waitFor([&] { return other.health().connected; }, 20000));
  other.takePilotRole();
  ASSERT_TRUE(waitFor([&] { return station.vehicleLink()->health().pilot_station == "other-pilot"; }, 10000));
  // The dock greys the settings out then; the controller still says what the vehicle answers.
  dock.refresh();
  EXPECT_FALSE(dock.exposureButton()->isEnabled());
  pilot.sendSetting("forward_camera.exposure", "0.5");
  ASSERT_TRUE(waitFor([&] { return pilot.lastSettingAccepted() == false; }, 10000)) << dock.settingText().toStdString();
  dock.refresh();
  EXPECT_TRUE(dock.settingText().contains("forward_camera.exposure = 0.5: REFUSED")) << dock.settingText().toStdString();
  EXPECT_TRUE(dock.settingText().contains("held by 'other-pilot'")) << dock.settingText().toStdString();
  dock.window()->grab().save(QString::fromStdString((dir / "refused.png").string()));
}

}  // namespace
}  // namespace tankside::gui
