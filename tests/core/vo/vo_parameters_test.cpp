#include "tankside/core/vo/vo_parameters.h"

#include <gtest/gtest.h>

#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/vo/body_motion.h"

namespace tankside::core {
namespace {

TEST(VoParameters, DefaultsAreTheOptionsAndTheSimulatorsScale) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const VoOptions options = voOptionsFrom(registry);
  EXPECT_DOUBLE_EQ(options.scale_m_per_px, DownwardCameraOptions{}.metresPerPixel());
  EXPECT_EQ(options.method, VoMethod::kRefined);
  EXPECT_EQ(options.resample_factor, VoOptions{}.resample_factor);
  EXPECT_DOUBLE_EQ(options.template_fraction, VoOptions{}.template_fraction);
  EXPECT_EQ(options.axes.body_from_image, CameraAxes{}.body_from_image);
}

TEST(VoParameters, SetValuesReachTheOptions) {
  ParameterRegistry registry;
  defineVoParameters(registry);
  registry.applyAssignment("vo.method=paper");
  registry.applyAssignment("vo.scale_m_per_px=0.0025");
  registry.applyAssignment("vo.resample_factor=2");
  registry.applyAssignment("vo.camera_axes=x=-u,y=+v");
  const VoOptions options = voOptionsFrom(registry);
  EXPECT_EQ(options.method, VoMethod::kPaper);
  EXPECT_DOUBLE_EQ(options.scale_m_per_px, 0.0025);
  EXPECT_EQ(options.resample_factor, 2);
  EXPECT_EQ(options.axes.body_from_image, (Eigen::Matrix2d() << -1, 0, 0, 1).finished());
  EXPECT_THROW(registry.applyAssignment("vo.resample_factor=0"), ParameterError);
  EXPECT_THROW(registry.applyAssignment("vo.camera_axes=x=+v,y=+v"), ParameterError);
}

TEST(CameraAxes, ParsesSignedAxesAndRefusesOthers) {
  EXPECT_EQ(CameraAxes::parse("x=+v,y=+u").body_from_image,
            (Eigen::Matrix2d() << 0, 1, 1, 0).finished());
  EXPECT_EQ(CameraAxes::parse("x=-v,y=-u").body_from_image,
            (Eigen::Matrix2d() << 0, -1, -1, 0).finished());
  for (const char* bad : {"x=+v,y=+v", "x=v,y=u", "", "y=+u,x=+v", "x=+w,y=+u"}) {
    EXPECT_THROW(CameraAxes::parse(bad), std::invalid_argument) << bad;
  }
  for (const char* choice : CameraAxes::kChoices)
    EXPECT_NO_THROW(CameraAxes::parse(choice)) << choice;
}

TEST(BodyMotion, IsEquationFourteenWithItsCovariance) {
  VoOptions options;
  options.scale_m_per_px = 0.002;
  ShiftEstimate shift;
  shift.du_px = 3.0;
  shift.dv_px = -5.0;
  shift.covariance_px2 << 0.04, 0.01, 0.01, 0.09;
  const BodyMotion motion = bodyMotionFromShift(shift, options);
  EXPECT_DOUBLE_EQ(motion.delta_m.x(), 0.002 * -5.0);  // dx = c dv
  EXPECT_DOUBLE_EQ(motion.delta_m.y(), 0.002 * 3.0);   // dy = c du
  EXPECT_NEAR(motion.covariance_m2(0, 0), 0.002 * 0.002 * 0.09, 1e-15);
  EXPECT_NEAR(motion.covariance_m2(1, 1), 0.002 * 0.002 * 0.04, 1e-15);
  EXPECT_NEAR(motion.covariance_m2(0, 1), 0.002 * 0.002 * 0.01, 1e-15);
}

TEST(BodyMotion, ScaleFromAKnownDistance) {
  EXPECT_DOUBLE_EQ(scaleFromShift(30.0, 40.0, 0.1), 0.002);
  EXPECT_THROW(scaleFromShift(0.2, 0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(scaleFromShift(30.0, 40.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
