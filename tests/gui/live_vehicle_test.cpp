// The station on a live vehicle: `tankside --connect` (MainWindow::connectVehicle) against a
// real second process (tankside-cli vehicle --sim), the link banner on loss and recovery,
// recording with a bookmark, and piloting with simulated key presses, asserted on what the
// vehicle itself reports (its telemetry and its true pose). Waits for arrival are generous (a
// loaded two-core machine); the values asserted are strict.
#include <cmath>
#include <filesystem>
#include <mutex>

#include <QApplication>
#include <QLineEdit>
#include <QPushButton>
#include <gtest/gtest.h>

#include "camera_view.h"
#include "child_process.h"
#include "gui_test_support.h"
#include "light_sim_vehicle.h"
#include "link_banner.h"
#include "link_health_panel.h"
#include "live_vehicle_views.h"
#include "main_window.h"
#include "map_view.h"
#include "pilot_controller.h"
#include "pilot_dock.h"
#include "plot_panel.h"
#include "plot_view.h"
#include "record_control.h"
#include "review_controller.h"
#include "station_controller.h"
#include "station_parameters.h"
#include "station_window_test.h"
#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/net/link_parameters.h"
#include "tankside/net/link_protocol.h"
#include "tankside/net/vehicle_link.h"
#include "tankside/operator.pb.h"
#include "telemetry_checks.h"
#include "test_output.h"

namespace tankside::gui {
namespace {

namespace fs = std::filesystem;
using tankside::testing::ChildProcess;
using testing::waitFor;

fs::path dirFor(const std::string& name) {
  const fs::path dir = tankside::testing::testOutputDirectory() / ("gui_live_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string endpoint(int port) { return "127.0.0.1:" + std::to_string(port); }

std::unique_ptr<ChildProcess> simVehicle(int port, const fs::path& dir, const std::string& tag) {
  return testing::lightSimVehicle(port, dir, tag);
}

class LiveVehicleTest : public testing::StationWindowTest {
 protected:
  void SetUp() override {
    StationWindowTest::SetUp();
    net::defineLinkParameters(registry_);
  }
};

TEST_F(LiveVehicleTest, ConnectDrawsTheVehicleRecordsAndShowsLinkLossAndRecovery) {
  const fs::path dir = dirFor("connect");
  const int port = tankside::testing::freePortPair();
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  // The station first, the vehicle after: it waits, says so, and picks the vehicle up.
  ASSERT_TRUE(window.connectVehicle(QString::fromStdString(endpoint(port))));
  StationController& station = *window.controller();
  LiveVehicleViews& live = *window.liveViews();
  ASSERT_NE(station.vehicleLink(), nullptr);
  ASSERT_TRUE(waitFor([&] { return live.banner()->state() == LinkBanner::State::kWaiting; }, 5000));
  EXPECT_TRUE(live.banner()->isVisible());
  EXPECT_TRUE(live.banner()->text().contains(QString::fromStdString(endpoint(port))))
      << live.banner()->text().toStdString();
  auto vehicle = simVehicle(port, dir, "vehicle");

  ASSERT_TRUE(waitFor([&] {
    const auto s = station.worker() != nullptr ? station.worker()->latest() : nullptr;
    return station.isLive() && window.forwardCamera()->hasFrame() && window.downwardCamera()->hasFrame() &&
           window.mapView()->drawnEstimate().has_value() && s && s->snapshot && s->snapshot->truth;
  }, 40000)) << vehicle->err();
  // Connected: no banner, and no "waiting" message left behind anywhere.
  ASSERT_TRUE(waitFor([&] { return live.banner()->state() == LinkBanner::State::kConnected; }, 5000));
  EXPECT_FALSE(live.banner()->isVisible());
  EXPECT_TRUE(window.messageText().isEmpty()) << window.messageText().toStdString();
  // The vehicle described its tank and its start: the station took both.
  const net::VehicleLink& link = *station.vehicleLink();
  ASSERT_TRUE(link.description());
  ASSERT_GT(link.description()->outline_size(), 0);
  EXPECT_EQ(station.description().outline_m.size(), static_cast<std::size_t>(link.description()->outline_size()));
  ASSERT_TRUE(station.description().initial_pose);
  EXPECT_DOUBLE_EQ(station.description().initial_pose->translation().x(), link.description()->start().x_m());
  EXPECT_DOUBLE_EQ(station.description().initial_pose->translation().y(), link.description()->start().y_m());
  // The health panel refreshes four times a second.
  EXPECT_TRUE(waitFor([&] { return live.linkHealth()->summaryText().contains("outline from the vehicle"); }, 3000))
      << live.linkHealth()->summaryText().toStdString();
  // The map draws the estimate of the state shown, which starts where the vehicle is.
  station.tickNow();
  const core::StationStatePtr shown = station.shownState();
  ASSERT_TRUE(shown && shown->snapshot && shown->snapshot->truth);
  const auto drawn = window.mapView()->drawnEstimate();
  ASSERT_TRUE(drawn);
  EXPECT_EQ(drawn->translation(), shown->snapshot->world_from_body.translation());
  EXPECT_LT((drawn->translation() - shown->snapshot->truth->translation()).norm(), 0.3);

  // The link-health panel shows the streams with their rates.
  ASSERT_TRUE(waitFor([&] {
    live.linkHealth()->refresh();
    return live.linkHealth()->cell(core::log::kHeadingTopic, LinkHealthPanel::kRate).toDouble() > 10.0;
  }, 10000));
  EXPECT_EQ(live.linkHealth()->cell(core::log::kHeadingTopic, LinkHealthPanel::kMalformed), "0");
  // The plots count from the link's first state, not in the vehicle's epoch seconds.
  window.review()->refreshPlots();
  const PlotView* laser_plot = window.plotPanel()->view("laser_range");
  ASSERT_TRUE(laser_plot != nullptr && laser_plot->cursorTime());
  EXPECT_GT(*laser_plot->cursorTime(), 0.0);
  EXPECT_LT(*laser_plot->cursorTime(), 600.0);
  EXPECT_GT(window.review()->plotOrigin(), 1e9);  // the vehicle stamps with the wall clock
  EXPECT_TRUE(live.linkHealth()->summaryText().contains("clock offset (vehicle - station)"))
      << live.linkHealth()->summaryText().toStdString();

  // Record two seconds with a bookmark and its note (the hotkey), then close the file.
  RecordControl& record = *live.recordControl();
  record.setDirectory(QString::fromStdString((dir / "missions").string()));
  ASSERT_TRUE(record.startRecording().isEmpty()) << record.messageText().toStdString();
  QTest::qWait(800);
  record.noteEdit()->setText("wall contact ahead");
  QApplication::setActiveWindow(&window);
  QTest::keyClick(&window, Qt::Key_B, Qt::ControlModifier);
  ASSERT_TRUE(waitFor([&] { return record.recorder().status().bookmarks == 1; }, 5000)) << record.messageText().toStdString();
  EXPECT_TRUE(record.noteEdit()->text().isEmpty());
  // A threshold tuned while recording goes into the log with the time it was made.
  registry_.setFromText("laser.threshold", "33");
  QTest::qWait(1200);
  record.refresh();
  EXPECT_TRUE(record.statusText().contains("REC")) << record.statusText().toStdString();
  EXPECT_TRUE(record.statusText().contains("1 parameter changes")) << record.statusText().toStdString();
  EXPECT_TRUE(record.statusText().contains("free on the disk")) << record.statusText().toStdString();
  ASSERT_TRUE(record.stopRecording().isEmpty());
  const net::RecordingStatus recorded = record.recorder().status();
  ASSERT_EQ(recorded.files.size(), 1u);
  EXPECT_EQ(recorded.bytes, fs::file_size(recorded.files.front()));
  EXPECT_GE(recorded.duration_s, 2.0);
  EXPECT_EQ(recorded.queue_overflows, 0u);
  {
    const core::log::McapReader reader = core::log::McapReader::open(recorded.files.front());
    EXPECT_TRUE(reader.problems().empty());
    std::map<std::string, std::uint64_t> counts;
    std::vector<tankside::Bookmark> bookmarks;
    reader.readMessages({}, [&](const core::log::McapMessageView& m) {
      ++counts[m.channel->topic];
      if (m.channel->topic == core::log::kBookmarkTopic) {
        tankside::Bookmark b;
        EXPECT_TRUE(b.ParseFromArray(m.data, static_cast<int>(m.size)));
        bookmarks.push_back(b);
      }
      return true;
    });
    EXPECT_GT(counts[core::log::kForwardImageTopic], 20u);
    EXPECT_GT(counts[core::log::kHeadingTopic], 20u);
    EXPECT_EQ(counts[std::string(net::kHeartbeatTopic)], 0u);
    ASSERT_EQ(bookmarks.size(), 1u);
    EXPECT_EQ(bookmarks[0].note(), "wall contact ahead");
    EXPECT_EQ(bookmarks[0].label(), "bookmark 1");
    EXPECT_EQ(counts[core::log::kParameterChangeTopic], 1u);
    EXPECT_GE(counts[core::log::kLinkStatisticsTopic], 1u);  // once a second of the recording
  }
  // Without a recording a bookmark is refused with the reason, not lost silently.
  EXPECT_FALSE(record.addBookmark().isEmpty());

  // The vehicle dies: the banner within about a second.
  vehicle->signal(SIGKILL);
  vehicle->wait(std::chrono::seconds(10));
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(waitFor([&] { return live.banner()->state() == LinkBanner::State::kLost; }, 10000));
  const double banner_after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_TRUE(live.banner()->isVisible());
  EXPECT_TRUE(live.banner()->text().contains("LINK LOST")) << live.banner()->text().toStdString();
  EXPECT_LE(banner_after_s, 1.5) << "the banner came " << banner_after_s << " s after the vehicle was killed";
  RecordProperty("banner_after_kill_s", std::to_string(banner_after_s));
  window.grab().save(QString::fromStdString((dir / "link_lost.png").string()));
  EXPECT_TRUE(waitFor([&] { return window.forwardCamera()->isStale(); }, 3000));

  // It comes back: the banner goes and frames flow again.
  auto again = simVehicle(port, dir, "again");
  ASSERT_TRUE(waitFor([&] { return live.banner()->state() == LinkBanner::State::kConnected; }, 30000)) << again->err();
  EXPECT_FALSE(live.banner()->isVisible());
  const core::Stamp before = window.forwardCamera()->frameStamp();
  ASSERT_TRUE(waitFor([&] { return window.forwardCamera()->frameStamp() > before; }, 30000));
  EXPECT_TRUE(window.messageText().isEmpty()) << window.messageText().toStdString();
  window.grab().save(QString::fromStdString((dir / "station_live.png").string()));
}

// The station binary itself, as a user starts it: `tankside --connect HOST:PORT`, with the
// vehicle already running; it watches it with the vehicle's own description.
TEST_F(LiveVehicleTest, TheStationBinaryConnectsFromTheCommandLine) {
  const fs::path dir = dirFor("binary");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  const fs::path shot = dir / "station.png";
  ChildProcess station(std::string(TANKSIDE_BINARY_DIR) + "/gui/tankside",
                       {"--connect", endpoint(port), "--settings", (dir / "layout.ini").string(), "--screenshot",
                        shot.string(), "--screenshot-delay", "12000"},
                       dir / "station");
  const auto code = station.wait(std::chrono::seconds(90));
  ASSERT_TRUE(code) << station.err();
  EXPECT_EQ(*code, 0) << station.err();
  const std::string log = station.err();
  EXPECT_NE(log.find("connecting to the vehicle at " + endpoint(port)), std::string::npos) << log;
  EXPECT_NE(log.find("connected to 'simulated paper-room'"), std::string::npos) << log;
  EXPECT_NE(log.find("station: watching simulated paper-room"), std::string::npos) << log;
  EXPECT_EQ(log.find("no usable forward camera calibration"), std::string::npos) << log;
  EXPECT_EQ(log.find("describes no tank outline"), std::string::npos) << log;
  const QImage image(QString::fromStdString(shot.string()));
  ASSERT_FALSE(image.isNull());
  EXPECT_GE(image.width(), 800);
}

// Telemetry and true poses as the vehicle publishes them, read by a second station.
class VehicleWatcher {
 public:
  explicit VehicleWatcher(int port) : link_(options(port)) {
    link_.setRawTap([this](const net::WireMessage& m, std::int64_t) {
      if (m.topic != net::kTelemetryTopic) return;
      link::Telemetry t;
      if (!t.ParseFromString(m.payload)) return;
      std::lock_guard lock(mutex_);
      telemetry_.push_back(t);
    });
    link_.start();
  }
  net::VehicleLink& link() { return link_; }
  // The newest true pose (drains the watcher's queue).
  std::optional<core::Pose2> pose() {
    while (auto e = link_.popEvent()) {
      if (const auto* p = std::get_if<core::GroundTruthPose>(&*e)) pose_ = p->world_from_body;
    }
    return pose_;
  }
  std::vector<link::Telemetry> telemetrySince(std::int64_t ns) {
    std::lock_guard lock(mutex_);
    std::vector<link::Telemetry> out;
    for (const auto& t : telemetry_) {
      if (t.timestamp_ns() >= ns) out.push_back(t);
    }
    return out;
  }

 private:
  static net::VehicleLinkOptions options(int port) {
    net::VehicleLinkOptions o;
    o.vehicle = {"127.0.0.1", static_cast<std::uint16_t>(port)};
    o.station_name = "watcher";
    o.decode_frames = false;
    return o;
  }
  net::VehicleLink link_;
  std::mutex mutex_;
  std::vector<link::Telemetry> telemetry_;
  std::optional<core::Pose2> pose_;
};

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TEST_F(LiveVehicleTest, KeysPilotTheVehicleAndLosingTheFocusZeroesItsThrustAtOnce) {
  const fs::path dir = dirFor("pilot");
  const int port = tankside::testing::freePortPair();
  auto vehicle = simVehicle(port, dir, "vehicle");
  VehicleWatcher watcher(port);
  MainWindow window(registry_, logger_, settingsPath());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  QApplication::setActiveWindow(&window);
  ASSERT_TRUE(window.connectVehicle(QString::fromStdString(endpoint(port))));
  StationController& station = *window.controller();
  PilotController& pilot = *window.liveViews()->pilot();
  PilotDock& dock = *window.liveViews()->pilotDock();
  ASSERT_TRUE(waitFor([&] {
    return station.vehicleLink()->health().connected && watcher.link().health().connected && watcher.pose();
  }, 40000)) << vehicle->err();
  EXPECT_TRUE(dock.roleText().contains("free")) << dock.roleText().toStdString();

  // Take the role with the dock's button.
  ASSERT_TRUE(waitFor([&] { return dock.takeButton()->isEnabled(); }, 5000));
  QTest::mouseClick(dock.takeButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return pilot.holdsRole(); }, 10000)) << pilot.lastRoleAnswer().toStdString();
  dock.refresh();
  EXPECT_TRUE(dock.roleText().contains("held by this station")) << dock.roleText().toStdString();
  // Not enabled: the station sends zero and the vehicle, piloted, holds still.
  ASSERT_TRUE(waitFor([&] {
    const auto t = watcher.link().telemetry();
    return t && t->control() == "pilot" && t->pilot_station() == station.vehicleLink()->stationName() &&
           t->surge() == 0.0 && t->sway() == 0.0 && t->yaw_rate() == 0.0;
  }, 10000));
  QTest::qWait(2500);  // what the route gave it dies away (response time 0.8 s)
  const core::Pose2 p0 = *watcher.pose();

  // Enable held, W held: full surge, as the vehicle reports it.
  window.liveViews()->pilotDock()->setFocus();
  QTest::keyPress(&window, Qt::Key_Space);
  QTest::keyPress(&window, Qt::Key_W);
  const double max_surge = registry_.real("pilot.max_surge");
  ASSERT_TRUE(waitFor([&] {
    const auto t = watcher.link().telemetry();
    return t && t->control() == "pilot" && t->surge() == max_surge;
  }, 5000)) << dock.enableText().toStdString();
  EXPECT_EQ(watcher.link().telemetry()->sway(), 0.0);
  EXPECT_EQ(watcher.link().telemetry()->yaw_rate(), 0.0);
  QTest::qWait(2000);
  const core::Pose2 p1 = *watcher.pose();
  const Eigen::Vector2d moved = p1.translation() - p0.translation();
  const Eigen::Vector2d heading(std::cos(p0.theta()), std::sin(p0.theta()));
  const double forward_m = moved.dot(heading);
  const double sideways_m = std::abs(moved.x() * -heading.y() + moved.y() * heading.x());
  // 0.6 of full surge (0.2 m/s) with a 0.8 s response over about 2 s: about 0.14 m.
  EXPECT_GT(forward_m, 0.06) << "moved " << moved.transpose();
  EXPECT_LT(forward_m, 0.35) << "moved " << moved.transpose();
  EXPECT_LT(sideways_m, 0.02) << "moved " << moved.transpose();
  EXPECT_LT(std::abs(wrapAngle(p1.theta() - p0.theta())), 0.02);
  dock.refresh();
  EXPECT_TRUE(dock.enableText().contains("ENABLED")) << dock.enableText().toStdString();
  EXPECT_TRUE(dock.ackText().contains("Acknowledged")) << dock.ackText().toStdString();
  // The dock shows what the vehicle reports (on a loaded machine a stalled station may even
  // let the vehicle's failsafe act for a moment; the dock must say so too).
  const auto reported = station.vehicleLink()->telemetry();
  ASSERT_TRUE(reported);
  EXPECT_TRUE(dock.vehicleText().startsWith("Vehicle reports: " + QString::fromStdString(reported->control())))
      << dock.vehicleText().toStdString() << " / " << reported->control();
  window.grab().save(QString::fromStdString((dir / "piloting.png").string()));

  // W released, Q held: a turn to the left (counter-clockwise), on the spot.
  QTest::keyRelease(&window, Qt::Key_W);
  QTest::keyPress(&window, Qt::Key_Q);
  const double max_yaw = registry_.real("pilot.max_yaw_rate");
  ASSERT_TRUE(waitFor([&] {
    const auto t = watcher.link().telemetry();
    return t && t->surge() == 0.0 && t->yaw_rate() == max_yaw;
  }, 5000));
  QTest::qWait(1500);
  const core::Pose2 p2 = *watcher.pose();
  EXPECT_GT(wrapAngle(p2.theta() - p1.theta()), 0.1);

  // Another window takes the focus while the pilot drives: zero at once, not after the
  // vehicle's failsafe delay, and the vehicle stays piloted (not "failsafe").
  QTest::keyPress(&window, Qt::Key_W);
  ASSERT_TRUE(waitFor([&] {
    const auto t = watcher.link().telemetry();
    return t && t->surge() == max_surge;
  }, 5000));
  QWidget other;
  other.resize(200, 100);
  other.show();
  const std::int64_t dropped_ns = net::VehicleLink::nowNs();
  QApplication::setActiveWindow(&other);
  ASSERT_TRUE(waitFor([&] {
    const auto t = watcher.link().telemetry();
    return t && t->surge() == 0.0 && t->yaw_rate() == 0.0;
  }, 5000));
  const std::optional<link::Telemetry> first_zero =
      tankside::testing::firstZeroThrustSince(watcher.telemetrySince(dropped_ns), dropped_ns);
  ASSERT_TRUE(first_zero);
  EXPECT_EQ(first_zero->control(), "pilot");
  const double zero_after_s = static_cast<double>(first_zero->timestamp_ns() - dropped_ns) * 1e-9;
  // The vehicle's telemetry runs at 20 Hz: the zero is in force by its next report.
  EXPECT_LE(zero_after_s, 0.25) << "zero thrust " << zero_after_s << " s after the focus was lost";
  RecordProperty("zero_thrust_after_focus_loss_s", std::to_string(zero_after_s));
  EXPECT_EQ(pilot.input().lastStop(), net::PilotStop::kFocusLost);
  // Zero stays while the window is away, whatever the keys did.
  QTest::qWait(600);
  EXPECT_EQ(watcher.link().telemetry()->surge(), 0.0);
  EXPECT_EQ(watcher.link().telemetry()->control(), "pilot");
  dock.refresh();
  EXPECT_TRUE(dock.enableText().contains("STOPPED")) << dock.enableText().toStdString();

  // Back, released: the vehicle follows its own control again.
  QApplication::setActiveWindow(&window);
  QTest::mouseClick(dock.releaseButton(), Qt::LeftButton);
  EXPECT_TRUE(waitFor([&] {
    const auto t = watcher.link().telemetry();
    return t && t->control() == "route";
  }, 10000));
}

}  // namespace
}  // namespace tankside::gui
