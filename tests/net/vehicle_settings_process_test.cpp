// Vehicle settings over the request channel, against a real `tankside-cli vehicle --sim`:
// the lasers turned off leave the forward frames without laser lines (the rangefinder finds
// no valid segment), turned on bring them back; the exposure scales the image; a bad value
// or an unknown setting is refused with a reason that reaches the station.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "child_process.h"
#include "tankside/core/laser/laser_rangefinder.h"
#include "tankside/net/vehicle_link.h"
#include "tankside/net/vehicle_link_source.h"
#include "test_output.h"

namespace tankside::net {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using tankside::testing::ChildProcess;
using tankside::testing::eventually;

// 320x240 cameras and a coarser floor, so the vehicle keeps real time on a loaded machine.
std::unique_ptr<ChildProcess> lightSimVehicle(int port, const fs::path& dir) {
  std::vector<std::string> args = {
      "vehicle", "--sim", "--bind", "127.0.0.1:" + std::to_string(port), "--exit-after", "60"};
  for (const char* s :
       {"sim.floor.texel_m=0.004", "sim.forward.width_px=320", "sim.forward.height_px=240",
        "sim.forward.cx_px=160", "sim.forward.cy_px=120", "sim.forward.fx_px=281",
        "sim.forward.fy_px=280", "sim.downward.width_px=320", "sim.downward.height_px=240",
        "sim.downward.focal_px=200"}) {
    args.push_back("--set");
    args.push_back(s);
  }
  return std::make_unique<ChildProcess>(tankside::testing::tanksideCliPath(), args,
                                        dir / "vehicle");
}

class VehicleSettings : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tankside::testing::testOutputDirectory() / "vehicle_settings";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    port_ = tankside::testing::freePortPair();
    vehicle_ = lightSimVehicle(port_, dir_);
    VehicleLinkOptions o;
    o.vehicle = {"127.0.0.1", static_cast<std::uint16_t>(port_)};
    o.station_name = "settings";
    link_ = std::make_unique<VehicleLink>(o);
    link_->start();
    ASSERT_TRUE(
        eventually([&] { return link_->health().connected && link_->calibration(true); }, 20s))
        << vehicle_->err();
    const auto camera = VehicleLinkSource(*link_).describe().forward_camera;
    ASSERT_TRUE(camera);
    rangefinder_ =
        std::make_unique<core::LaserRangefinder>(*camera, core::LaserRangefinderOptions{});
  }

  // The acknowledgement of request `id`.
  std::optional<Ack> ackOf(std::uint64_t id) {
    std::optional<Ack> found;
    eventually(
        [&] {
          while (auto a = link_->popAck()) {
            if (a->request_id == id) found = a;
          }
          return found.has_value();
        },
        10s);
    return found;
  }

  // The next `count` forward frames captured after `after_ns` (vehicle clock).
  std::vector<core::ForwardFrame> framesAfter(std::int64_t after_ns, int count) {
    std::vector<core::ForwardFrame> frames;
    eventually(
        [&] {
          if (auto f = link_->takeForwardFrame(); f && f->header.capture.nanoseconds() > after_ns) {
            frames.push_back(std::move(*f));
          }
          return static_cast<int>(frames.size()) >= count;
        },
        20s);
    return frames;
  }

  fs::path dir_;
  int port_ = 0;
  std::unique_ptr<ChildProcess> vehicle_;
  std::unique_ptr<VehicleLink> link_;
  std::unique_ptr<core::LaserRangefinder> rangefinder_;
};

TEST_F(VehicleSettings, LasersOffLeaveNoValidSegmentAndOnBringThemBack) {
  // Before: the route's frames show the walls' laser lines.
  std::size_t most_valid = 0;
  for (const auto& f : framesAfter(0, 10))
    most_valid = std::max(most_valid, rangefinder_->measure(f.image_bgr).validCount());
  ASSERT_GE(most_valid, 10u);

  const auto off = ackOf(link_->sendSetting("lasers", "off"));
  ASSERT_TRUE(off);
  EXPECT_TRUE(off->accepted) << off->reason;
  EXPECT_EQ(off->kind, "setting");
  EXPECT_GT(off->applied_ns, 0);
  const auto dark = framesAfter(off->applied_ns, 15);
  ASSERT_EQ(dark.size(), 15u);
  for (const auto& f : dark) EXPECT_EQ(rangefinder_->measure(f.image_bgr).validCount(), 0u);

  const auto on = ackOf(link_->sendSetting("lasers", "on"));
  ASSERT_TRUE(on);
  EXPECT_TRUE(on->accepted) << on->reason;
  std::size_t frames_with_lines = 0;
  for (const auto& f : framesAfter(on->applied_ns, 10)) {
    if (rangefinder_->measure(f.image_bgr).validCount() >= 10) ++frames_with_lines;
  }
  EXPECT_GE(frames_with_lines, 8u);
}

TEST_F(VehicleSettings, OneLaserOffLeavesNoPairAndExposureScalesTheImage) {
  const auto lower_off = ackOf(link_->sendSetting("lasers.lower", "off"));
  ASSERT_TRUE(lower_off);
  EXPECT_TRUE(lower_off->accepted) << lower_off->reason;
  // One line alone gives no separation, so no range.
  for (const auto& f : framesAfter(lower_off->applied_ns, 8))
    EXPECT_EQ(rangefinder_->measure(f.image_bgr).validCount(), 0u);

  auto meanOf = [](const std::vector<core::ForwardFrame>& frames) {
    double sum = 0.0;
    for (const auto& f : frames) sum += cv::mean(f.image_bgr)[1];
    return sum / static_cast<double>(frames.size());
  };
  const auto normal = ackOf(link_->sendSetting("forward_camera.exposure", "1"));
  ASSERT_TRUE(normal && normal->accepted);
  const double nominal = meanOf(framesAfter(normal->applied_ns, 6));
  const auto dim = ackOf(link_->sendSetting("forward_camera.exposure", "0.25"));
  ASSERT_TRUE(dim);
  EXPECT_TRUE(dim->accepted) << dim->reason;
  const double dimmed = meanOf(framesAfter(dim->applied_ns, 6));
  // A quarter of the light, plus the sensor's noise floor that the exposure does not scale.
  EXPECT_GT(dimmed, 0.15 * nominal);
  EXPECT_LT(dimmed, 0.40 * nominal);
}

TEST_F(VehicleSettings, BadValuesAndUnknownSettingsAreRefusedWithTheirReason) {
  const auto too_bright = ackOf(link_->sendSetting("forward_camera.exposure", "100"));
  ASSERT_TRUE(too_bright);
  EXPECT_FALSE(too_bright->accepted);
  EXPECT_NE(too_bright->reason.find("forward_camera.exposure: 100 is outside [0.05, 20]"),
            std::string::npos)
      << too_bright->reason;
  const auto garbled = ackOf(link_->sendSetting("lasers", "maybe"));
  ASSERT_TRUE(garbled);
  EXPECT_FALSE(garbled->accepted);
  EXPECT_NE(garbled->reason.find("'maybe' is neither on nor off"), std::string::npos)
      << garbled->reason;
  const auto unknown = ackOf(link_->sendSetting("sonar.gain", "3"));
  ASSERT_TRUE(unknown);
  EXPECT_FALSE(unknown->accepted);
  EXPECT_NE(unknown->reason.find("no setting 'sonar.gain'"), std::string::npos) << unknown->reason;

  // While another station pilots, this one changes nothing.
  VehicleLinkOptions o;
  o.vehicle = {"127.0.0.1", static_cast<std::uint16_t>(port_)};
  o.station_name = "pilot";
  VehicleLink pilot(o);
  pilot.start();
  ASSERT_TRUE(eventually([&] { return pilot.health().connected; }, 20s));
  const std::uint64_t take = pilot.takePilotRole();
  std::optional<Ack> taken;
  ASSERT_TRUE(eventually(
      [&] {
        while (auto a = pilot.popAck()) {
          if (a->request_id == take) taken = a;
        }
        return taken.has_value();
      },
      10s));
  ASSERT_TRUE(taken->accepted) << taken->reason;
  const auto not_pilot = ackOf(link_->sendSetting("lasers", "off"));
  ASSERT_TRUE(not_pilot);
  EXPECT_FALSE(not_pilot->accepted);
  EXPECT_NE(not_pilot->reason.find("held by 'pilot'"), std::string::npos) << not_pilot->reason;
}

}  // namespace
}  // namespace tankside::net
