#include "tankside/core/sim/camera_controls.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "sim_test_scenarios.h"
#include "tankside/core/laser/laser_rangefinder.h"
#include "tankside/core/sim/forward_camera_renderer.h"

namespace tankside::core {
namespace {

TEST(CameraControls, ReadsEachSettingAndRefusesBadOnesWithTheReason) {
  CameraControls c;
  EXPECT_EQ(applyVehicleSetting(c, "lasers", "off"), "");
  EXPECT_FALSE(c.upper_laser_on);
  EXPECT_FALSE(c.lower_laser_on);
  EXPECT_EQ(applyVehicleSetting(c, "lasers.upper", "on"), "");
  EXPECT_TRUE(c.upper_laser_on);
  EXPECT_FALSE(c.lower_laser_on);
  EXPECT_EQ(applyVehicleSetting(c, "lasers.lower", "1"), "");
  EXPECT_TRUE(c.lower_laser_on);
  EXPECT_EQ(applyVehicleSetting(c, "forward_camera.exposure", "0.5"), "");
  EXPECT_DOUBLE_EQ(c.forward_exposure, 0.5);
  EXPECT_EQ(applyVehicleSetting(c, "down_camera.exposure", "2"), "");
  EXPECT_DOUBLE_EQ(c.downward_exposure, 2.0);

  const CameraControls before = c;
  EXPECT_EQ(applyVehicleSetting(c, "lasers", "dim"), "lasers: 'dim' is neither on nor off");
  EXPECT_EQ(applyVehicleSetting(c, "forward_camera.exposure", "0.5x"),
            "forward_camera.exposure: '0.5x' is not a number");
  EXPECT_EQ(applyVehicleSetting(c, "forward_camera.exposure", "nan"),
            "forward_camera.exposure: 'nan' is not a number");
  EXPECT_EQ(applyVehicleSetting(c, "down_camera.exposure", "0.01"),
            "down_camera.exposure: 0.01 is outside [0.05, 20] (1 = nominal)");
  EXPECT_EQ(
      applyVehicleSetting(c, "sonar", "on").rfind("no setting 'sonar' (there are lasers, ", 0), 0u);
  EXPECT_EQ(c, before);  // nothing refused changed anything
}

TEST(CameraControls, LasersOffLeaveTheRangefinderNoSegmentAndExposureScalesTheFrame) {
  const TankGeometry tank(test::boxScenario(20.0, 20.0, Pose2(10.0, 10.0, 0.0)));
  const Pose2 pose(18.0, 10.0, 0.0);  // 2 m from a wall square to the camera
  const ForwardCameraOptions options = ForwardCameraOptions::clean();
  LaserRangefinder rangefinder(options.camera(), LaserRangefinderOptions{});
  ForwardCameraRenderer on(options, tank, 5);
  const cv::Mat lit = on.render(pose);
  EXPECT_GE(rangefinder.measure(lit).validCount(), 20u);

  ForwardCameraRenderer off(options, tank, 5);
  off.setLaserOn(0, false);
  off.setLaserOn(1, false);
  EXPECT_EQ(rangefinder.measure(off.render(pose)).validCount(), 0u);
  off.setLaserOn(1, true);  // one line alone: no separation, no range
  EXPECT_EQ(rangefinder.measure(off.render(pose)).validCount(), 0u);
  off.setLaserOn(0, true);
  EXPECT_GE(rangefinder.measure(off.render(pose)).validCount(), 20u);

  ForwardCameraRenderer dim(options, tank, 5);
  dim.setExposure(0.5);
  const double ratio = cv::mean(dim.render(pose))[0] / cv::mean(lit)[0];
  EXPECT_NEAR(ratio, 0.5, 0.05);  // the noise is added after the exposure
  EXPECT_THROW(dim.setExposure(50.0), std::invalid_argument);
  EXPECT_THROW(dim.setLaserOn(2, true), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
