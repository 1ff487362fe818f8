// The hardware bridge as a real process: two cameras from video files this test writes and a
// compass on a pseudo-terminal this test feeds with NMEA sentences, good and bad, until the
// device disappears.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "child_process.h"
#include "tankside/net/vehicle_link.h"
#include "test_output.h"

namespace tankside::net {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using tankside::testing::eventually;

void writeVideo(const fs::path& path, int frames, const cv::Scalar& colour) {
  cv::VideoWriter writer(path.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                         cv::Size(320, 240));
  ASSERT_TRUE(writer.isOpened()) << path;
  for (int i = 0; i < frames; ++i) {
    cv::Mat image(240, 320, CV_8UC3, colour);
    cv::circle(image, {20 + 5 * i, 120}, 15, cv::Scalar(255, 255, 255), -1);
    writer.write(image);
  }
}

std::string sentence(const std::string& body) {
  unsigned sum = 0;
  for (const char c : body) sum ^= static_cast<unsigned char>(c);
  char hex[4];
  std::snprintf(hex, sizeof(hex), "%02X", sum);
  return "$" + body + "*" + hex + "\r\n";
}

std::uint64_t counter(const link::Telemetry& t, const std::string& name) {
  const auto it = t.counters().find(name);
  return it == t.counters().end() ? 0 : it->second;
}

TEST(BridgeProcess, CamerasFromFilesAndACompassOnAPseudoTerminal) {
  const fs::path dir = tankside::testing::testOutputDirectory() / "link_bridge";
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeVideo(dir / "forward.avi", 30, cv::Scalar(0, 120, 0));
  writeVideo(dir / "down.avi", 30, cv::Scalar(90, 90, 90));
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  ASSERT_EQ(::fcntl(master, F_SETFD, FD_CLOEXEC), 0);  // the bridge must not hold the master
  const std::string slave = ::ptsname(master);
  const int port = tankside::testing::freePortPair();
  tankside::testing::ChildProcess bridge(
      tankside::testing::tanksideCliPath(),
      {"vehicle", "--forward-camera", (dir / "forward.avi").string(), "--down-camera", (dir / "down.avi").string(),
       "--compass", slave, "--baud", "9600", "--bind", "127.0.0.1:" + std::to_string(port), "--exit-after", "60"},
      dir / "bridge");
  VehicleLinkOptions options;
  options.vehicle = {"127.0.0.1", static_cast<std::uint16_t>(port)};
  options.station_name = "bench";
  VehicleLink link(options);
  link.start();
  ASSERT_TRUE(eventually([&] { return link.health().connected; }, 20s)) << bridge.err();
  std::optional<core::ForwardFrame> forward;
  std::optional<core::DownwardFrame> down;
  ASSERT_TRUE(eventually(
      [&] {
        if (auto f = link.takeForwardFrame()) forward = f;
        if (auto d = link.takeDownwardFrame()) down = d;
        return forward && down;
      },
      20s))
      << bridge.err();
  EXPECT_EQ(forward->image_bgr.size(), cv::Size(320, 240));
  EXPECT_GT(forward->image_bgr.at<cv::Vec3b>(10, 10)[1], 90);  // the green of the forward video
  EXPECT_EQ(down->image.size(), cv::Size(320, 240));
  ASSERT_TRUE(eventually([&] {
    const auto t = link.telemetry();
    return t && t->sensors().count("compass") && t->sensors().at("compass") == "ok";
  }, 20s)) << bridge.err();

  // Good sentences, garbage, bad checksums, another sentence type.
  std::string feed;
  feed += sentence("HEHDT,90.0,T");        // 0 rad
  feed += "garbage that is not NMEA\r\n";
  std::string bad = sentence("HEHDT,45.0,T");
  bad[bad.size() - 3] = bad[bad.size() - 3] == 'A' ? 'B' : 'A';  // corrupt the checksum
  feed += bad;
  feed += sentence("HCHDM,0.0,M");          // +pi/2
  feed += sentence("GPGGA,123519,4807.038,N");
  feed += std::string(400, '#') + "\r\n";   // too long for NMEA
  feed += sentence("HCHDG,180.0,0.0,E,0.0,E");  // -pi/2
  ASSERT_EQ(::write(master, feed.data(), feed.size()), static_cast<ssize_t>(feed.size()));
  std::vector<double> headings;
  ASSERT_TRUE(eventually(
      [&] {
        while (auto e = link.popEvent()) {
          if (const auto* h = std::get_if<core::HeadingMeasurement>(&*e)) headings.push_back(h->heading_rad);
        }
        return headings.size() >= 3;
      },
      20s))
      << bridge.err();
  ASSERT_EQ(headings.size(), 3u);
  EXPECT_NEAR(headings[0], 0.0, 1e-9);
  EXPECT_NEAR(headings[1], M_PI / 2.0, 1e-9);
  EXPECT_NEAR(headings[2], -M_PI / 2.0, 1e-9);
  ASSERT_TRUE(eventually([&] {
    const auto t = link.telemetry();
    return t && counter(*t, "nmea_headings") == 3 && counter(*t, "nmea_bad_checksum") == 1 &&
           counter(*t, "nmea_garbage") == 2 && counter(*t, "nmea_other") == 1;
  }, 10s));

  // The device disappears: the compass says so, the cameras go on.
  ::close(master);
  ASSERT_TRUE(eventually([&] {
    const auto t = link.telemetry();
    return t && t->sensors().count("compass") && t->sensors().at("compass").find("disappeared") != std::string::npos;
  }, 20s)) << bridge.err();
  while (link.takeForwardFrame()) {
  }
  EXPECT_TRUE(eventually([&] { return link.takeForwardFrame().has_value(); }, 10s));
  EXPECT_TRUE(link.health().connected);
  bridge.signal(SIGTERM);
  const auto code = bridge.wait(20s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 0) << bridge.err();
}

}  // namespace
}  // namespace tankside::net
