#include "tankside/core/vo/visual_odometry_stage.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include "tankside/core/model/pose2.h"
#include "tankside/core/sim/downward_camera_renderer.h"
#include "tankside/core/sim/floor_texture.h"

namespace tankside::core {
namespace {

class VisualOdometryStageTest : public ::testing::Test {
 protected:
  VisualOdometryStageTest()
      : floor_(FloorTextureOptions::clean(), {0.0, 0.0}, {2.0, 2.0}, 8), renderer_(camera_, floor_, 9) {}

  DownwardFrame frameAt(const Pose2& pose, std::uint64_t sequence) {
    DownwardFrame frame;
    frame.header.sequence = sequence;
    frame.header.capture = Stamp::fromNanoseconds(static_cast<std::int64_t>(sequence) * 33'000'000);
    frame.image = renderer_.render(pose);
    return frame;
  }

  DownwardCameraOptions camera_ = DownwardCameraOptions::clean();
  FloorTexture floor_;
  DownwardCameraRenderer renderer_;
};

TEST_F(VisualOdometryStageTest, SumsBodyMotionOverAStraightRun) {
  VisualOdometryStage stage(VoOptions{});
  // Forward 3.3 mm and left 0.7 mm per frame, the start turned 0.4 rad in the world.
  const Pose2 start(1.0, 1.0, 0.4);
  const Pose2 step(0.0033, 0.0007, 0.0);
  Pose2 pose = start;
  EXPECT_FALSE(stage.process(frameAt(pose, 0)).has_value());
  EXPECT_FALSE(stage.lastResult().has_reference);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (std::uint64_t k = 1; k <= 20; ++k) {
    pose = pose * step;
    const auto odometry = stage.process(frameAt(pose, k));
    ASSERT_TRUE(odometry.has_value()) << stage.lastResult().shift.reason;
    EXPECT_EQ(odometry->header.sequence, k);
    EXPECT_GT(odometry->covariance_m2.determinant(), 0.0);
    sum += odometry->delta_m;
  }
  // 0.6 % of the run: the alignment's interpolation bias repeats at a constant sub-pixel phase.
  EXPECT_NEAR(sum.x(), 20 * 0.0033, 4e-4);
  EXPECT_NEAR(sum.y(), 20 * 0.0007, 4e-4);
  EXPECT_EQ(stage.counts().increments, 20u);
}

TEST_F(VisualOdometryStageTest, AFailedFrameKeepsTheReferenceSoNoMotionIsLost) {
  VisualOdometryStage stage(VoOptions{});
  const Pose2 a(1.0, 1.0, 0.0);
  const Pose2 b = a * Pose2(0.004, 0.0, 0.0);
  const Pose2 c = b * Pose2(0.004, 0.0, 0.0);
  stage.process(frameAt(a, 0));
  ASSERT_TRUE(stage.process(frameAt(b, 1)).has_value());
  DownwardFrame dark = frameAt(b, 2);
  dark.image.setTo(cv::Scalar::all(0));  // the lamp failed for one frame
  EXPECT_FALSE(stage.process(dark).has_value());
  EXPECT_FALSE(stage.lastResult().shift.valid);
  EXPECT_FALSE(stage.lastResult().shift.reason.empty());
  const auto after = stage.process(frameAt(c, 3));
  ASSERT_TRUE(after.has_value()) << stage.lastResult().shift.reason;
  EXPECT_EQ(stage.lastResult().reference_sequence, 1u);
  EXPECT_NEAR(after->delta_m.x(), 0.004, 1e-4);
  EXPECT_EQ(stage.counts().rejected, 1u);
  EXPECT_EQ(stage.counts().references_dropped, 0u);
}

TEST_F(VisualOdometryStageTest, AFrameOfAnotherSizeRestartsTheStage) {
  VisualOdometryStage stage(VoOptions{});
  stage.process(frameAt(Pose2(1.0, 1.0, 0.0), 0));
  DownwardFrame small = frameAt(Pose2(1.0, 1.0, 0.0), 1);
  cv::resize(small.image, small.image, cv::Size(320, 240));
  EXPECT_FALSE(stage.process(small).has_value());
  EXPECT_FALSE(stage.lastResult().has_reference);
  EXPECT_EQ(stage.counts().restarts, 2u);
  DownwardFrame empty;
  EXPECT_THROW(stage.process(empty), std::invalid_argument);
}

TEST_F(VisualOdometryStageTest, MotionFollowsTheSimulatorsAxesConvention) {
  // Eq. 14 with the default axes: forward motion is +x, leftward +y, whatever the heading.
  // The steps turn the motion sideways from one frame to the next, which no vehicle's
  // acceleration does: geometry only.
  VoOptions options;
  options.max_acceleration_mps2 = 0.0;
  VisualOdometryStage stage(options);
  const Pose2 a(1.2, 0.9, -2.0);
  stage.process(frameAt(a, 0));
  const auto forward = stage.process(frameAt(a * Pose2(0.01, 0.0, 0.0), 1));
  ASSERT_TRUE(forward.has_value());
  EXPECT_NEAR(forward->delta_m.x(), 0.01, 1e-4);
  EXPECT_NEAR(forward->delta_m.y(), 0.0, 1e-4);
  const auto left = stage.process(frameAt(a * Pose2(0.01, 0.008, 0.0), 2));
  ASSERT_TRUE(left.has_value());
  EXPECT_NEAR(left->delta_m.x(), 0.0, 1e-4);
  EXPECT_NEAR(left->delta_m.y(), 0.008, 1e-4);
}

TEST_F(VisualOdometryStageTest, TheRefinedMethodMeasuresTheTurn) {
  VoOptions options;
  VisualOdometryStage stage(options);
  const Pose2 a(1.1, 0.8, 0.7);
  stage.process(frameAt(a, 0));
  for (const double turn : {0.012, -0.02}) {
    const auto odometry = stage.process(frameAt(a * Pose2(0.003, 0.0, turn), turn > 0 ? 1 : 2));
    ASSERT_TRUE(odometry.has_value()) << stage.lastResult().shift.reason;
    ASSERT_TRUE(odometry->rotation_rad.has_value());
    // Counter-clockwise positive, as the vehicle turned; to about 1e-4 rad on the simulator's
    // floor (vo_rotation_accuracy measures it).
    EXPECT_NEAR(*odometry->rotation_rad, turn, 3e-4);
    EXPECT_GE(odometry->rotation_variance_rad2, options.min_rotation_sigma_rad * options.min_rotation_sigma_rad);
    stage.reset();
    stage.process(frameAt(a, 0));
  }
  options.method = VoMethod::kPaper;
  VisualOdometryStage paper(options);
  paper.process(frameAt(a, 0));
  const auto odometry = paper.process(frameAt(a * Pose2(0.003, 0.0, 0.012), 1));
  ASSERT_TRUE(odometry.has_value());
  EXPECT_FALSE(odometry->rotation_rad.has_value()) << "the paper's method measures no turn";
}

// A pool floor of 15 cm glazed tiles: every period of the grout grid is a peak about as high
// as the true one. The vehicle cruises at 0.15 m/s (5 mm a frame at 30 frames a second), and
// now and then a frame is lost upstream.
struct TiledRun {
  std::uint64_t increments = 0;
  std::uint64_t rejected = 0;
  double worst_error_m = 0.0;  // of any increment against the true motion
};

TiledRun runOverTiles(const VoOptions& options, int keep_one_in = 0) {
  FloorTextureOptions tiles = FloorTextureOptions::clean();
  tiles.pattern = FloorPattern::kTiles;
  const FloorTexture floor(tiles, {0.0, 0.0}, {2.0, 2.0}, 21);
  const DownwardCameraOptions camera = DownwardCameraOptions::clean();
  DownwardCameraRenderer renderer(camera, floor, 5);
  VisualOdometryStage stage(options);
  const Pose2 step(0.005, 0.0012, 0.0);
  Pose2 pose(0.7, 0.8, 0.3);
  Pose2 reference_pose = pose;  // where the stage's reference frame was taken
  TiledRun run;
  for (std::uint64_t k = 0; k < 60u * static_cast<std::uint64_t>(std::max(1, keep_one_in)); ++k) {
    pose = pose * step;
    if (k % 17 == 9) continue;  // lost before it reached the station
    if (keep_one_in > 0 && k % static_cast<std::uint64_t>(keep_one_in) != 0) continue;  // a station that keeps up with only some
    DownwardFrame frame;
    frame.header.sequence = k;
    frame.header.capture = Stamp::fromNanoseconds(static_cast<std::int64_t>(k) * 33'333'333);
    frame.image = renderer.render(pose);
    const std::uint64_t dropped = stage.counts().references_dropped;
    const auto odometry = stage.process(frame);
    if (odometry) {
      const Pose2 truth = reference_pose.inverse() * pose;
      run.worst_error_m = std::max(run.worst_error_m, (odometry->delta_m - Eigen::Vector2d(truth.x(), truth.y())).norm());
      ++run.increments;
    }
    // The frame became the reference: matched, first, or the old reference given up.
    if (odometry || !stage.lastResult().has_reference || stage.counts().references_dropped > dropped) {
      reference_pose = pose;
    }
  }
  run.rejected = stage.counts().rejected;
  return run;
}

TEST(VisualOdometryStageTiles, ATiledFloorIsTrackedWithinWhatTheVehicleCanReach) {
  const TiledRun bounded = runOverTiles(VoOptions{});
  EXPECT_GE(bounded.increments, 50u) << bounded.rejected << " frames refused";
  // Never a neighbouring period (0.15 m off): every increment within a millimetre.
  EXPECT_LT(bounded.worst_error_m, 1e-3);
  // Without the bound, the other periods compete with the true one and most frames are
  // refused as ambiguous (or one is taken): the bound is what tracks the floor.
  VoOptions unbounded;
  unbounded.max_speed_mps = 0.0;
  const TiledRun free = runOverTiles(unbounded);
  EXPECT_TRUE(free.increments < bounded.increments / 2 || free.worst_error_m > 0.1)
      << free.increments << " increments, worst " << free.worst_error_m << " m";
}

TEST(VisualOdometryStageTiles, AStationThatKeepsOnlySomeFramesStillTracksTheTiles) {
  // Three frames of four lost (a station that cannot keep up): 20 px between the frames it
  // keeps, 40 px where a frame lost upstream doubles the gap. The top speed alone reaches 70 px
  // from no motion in that time, 137 px across a double gap: there the pattern's neighbouring
  // period (150 px off the true shift) competes. The acceleration bound about the predicted
  // shift reaches 30 px, 92 px across a double gap, and leaves it out.
  const TiledRun bounded = runOverTiles(VoOptions{}, 4);
  EXPECT_GE(bounded.increments, 54u) << bounded.rejected << " frames refused";
  EXPECT_LT(bounded.worst_error_m, 1e-3);
  VoOptions speed_only;
  speed_only.max_acceleration_mps2 = 0.0;
  const TiledRun speed = runOverTiles(speed_only, 4);
  EXPECT_LT(speed.increments + 5, bounded.increments) << speed.rejected << " frames refused";
}

TEST_F(VisualOdometryStageTest, AShiftBeyondTheVehiclesTopSpeedIsNoMatch) {
  VoOptions options;
  options.max_speed_mps = 0.5;
  VisualOdometryStage stage(options);
  const Pose2 a(1.0, 1.0, 0.2);
  stage.process(frameAt(a, 0));
  // 40 mm in 33 ms is 1.2 m/s: the floor may well match there, but the vehicle cannot have
  // moved so far.
  const DownwardFrame fast = frameAt(a * Pose2(0.04, 0.0, 0.0), 1);
  EXPECT_FALSE(stage.process(fast).has_value());
  EXPECT_NE(stage.lastResult().shift.reason.find("no alignment within"), std::string::npos)
      << stage.lastResult().shift.reason;
  // A vehicle this fast is told so, and then it is a match.
  options.max_speed_mps = 2.0;
  VisualOdometryStage fast_vehicle(options);
  fast_vehicle.process(frameAt(a, 0));
  const auto odometry = fast_vehicle.process(fast);
  ASSERT_TRUE(odometry.has_value()) << fast_vehicle.lastResult().shift.reason;
  EXPECT_NEAR(odometry->delta_m.x(), 0.04, 2e-4);
}

TEST_F(VisualOdometryStageTest, StampsThatDoNotIncreaseBoundNothing) {
  VisualOdometryStage stage(VoOptions{});
  const Pose2 a(1.0, 1.0, 0.2);
  DownwardFrame first = frameAt(a, 0);
  DownwardFrame second = frameAt(a * Pose2(0.04, 0.0, 0.0), 1);
  second.header.capture = first.header.capture;  // a log whose camera stamps repeat
  stage.process(first);
  const auto odometry = stage.process(second);
  ASSERT_TRUE(odometry.has_value()) << stage.lastResult().shift.reason;
  EXPECT_NEAR(odometry->delta_m.x(), 0.04, 2e-4);
}

TEST(BodyMotion, TheTurnFollowsTheCameraToBodyAxes) {
  ShiftEstimate shift;
  shift.dtheta_rad = 0.02;
  shift.dtheta_variance_rad2 = 1e-8;
  VoOptions options;
  // The seed's mount mirrors (x=+v, y=+u): the image turns +u towards +v as the vehicle turns left.
  const BodyMotion mirrored = bodyMotionFromShift(shift, options);
  ASSERT_TRUE(mirrored.rotation_rad.has_value());
  EXPECT_DOUBLE_EQ(*mirrored.rotation_rad, 0.02);
  EXPECT_DOUBLE_EQ(mirrored.rotation_variance_rad2, 1e-8);
  options.axes = CameraAxes::parse("x=-v,y=+u");  // no mirror: the image turns the other way
  EXPECT_DOUBLE_EQ(*bodyMotionFromShift(shift, options).rotation_rad, -0.02);
}

}  // namespace
}  // namespace tankside::core
