// The runner over synthetic event streams: scans become corners become landmarks.
#include "tankside/core/slam/slam_runner.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "../features/synthetic_scan.h"
#include "tankside/core/eval/trajectory_metrics.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/slam/fast_slam.h"
#include "tankside/core/slam/odometry_gap.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core {
namespace {

using testing::Wall;

EventHeader at(double t) {
  EventHeader h;
  h.capture = Stamp::fromSeconds(t);
  h.receive = h.capture;
  return h;
}

// A 6 m x 4 m room with a pillar, driven around twice with dense scans and noisy odometry.
std::vector<SensorEvent> roomTrial(unsigned seed) {
  const std::vector<Wall> walls = {{{0, 0}, {6, 0}}, {{6, 0}, {6, 4}}, {{6, 4}, {0, 4}}, {{0, 4}, {0, 0}},
                                   {{2.5, 1.6}, {3.5, 1.6}}, {{3.5, 1.6}, {3.5, 2.4}},
                                   {{3.5, 2.4}, {2.5, 2.4}}, {{2.5, 2.4}, {2.5, 1.6}}};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<SensorEvent> events;
  Pose2 truth(1.0, 0.8, 0.0);
  double t = 0.0;
  const auto addStep = [&](const Pose2& delta) {
    truth = truth * delta;
    t += 0.5;
    // Odometry with a 3% scale error and noise, as wheel odometry has.
    const Pose2 reported(delta.x() * 1.03 + 0.01 * n(rng), delta.y() + 0.005 * n(rng),
                         delta.theta() * 0.97 + 0.01 * n(rng));
    events.push_back(PoseDeltaOdometry{at(t), reported});
    events.push_back(RangeScanEvent{at(t), testing::castScan(walls, truth, testing::denseLayout(), 0.01, 0.0, rng, false)});
    events.push_back(GroundTruthPose{at(t), truth});
  };
  events.push_back(GroundTruthPose{at(0.0), truth});
  for (int lap = 0; lap < 2; ++lap) {
    for (int side = 0; side < 4; ++side) {
      const int steps = side % 2 == 0 ? 20 : 12;  // 4 m and 2.4 m sides at 0.2 m a step
      for (int k = 0; k < steps; ++k) addStep(Pose2(0.2, 0.0, 0.0));
      for (int k = 0; k < 6; ++k) addStep(Pose2(0.0, 0.0, kPi / 12));  // turn left on the spot
    }
  }
  return events;
}

SlamRunOptions defaults() {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  return slamRunOptionsFrom(registry);
}

TEST(SlamRunner, CornersFromDenseScansBeatDeadReckoning) {
  const auto events = roomTrial(3);
  SlamRunOptions options = defaults();
  options.scan_matching = false;  // the corners alone
  SlamRunner ekf(options, Pose2(1.0, 0.8, 0.0), false);
  options.filter = "deadreckon";
  SlamRunner dr(options, Pose2(1.0, 0.8, 0.0), false);
  for (const auto& e : events) {
    ekf.process(e);
    dr.process(e);
  }
  EXPECT_GT(ekf.counts().corners, 100u);
  const TrajectoryMetrics m_ekf = evaluateTrajectory(ekf.trajectory(), ekf.truth());
  const TrajectoryMetrics m_dr = evaluateTrajectory(dr.trajectory(), dr.truth());
  ASSERT_TRUE(m_ekf.ate_rmse_m && m_dr.ate_rmse_m);
  EXPECT_LT(*m_ekf.max_error_m, 0.25);
  EXPECT_LT(*m_ekf.ate_rmse_m * 2.0, *m_dr.ate_rmse_m)
      << "ekf " << *m_ekf.ate_rmse_m << " m vs dead reckoning " << *m_dr.ate_rmse_m << " m";
  // Four room corners and four pillar corners: no more permanent landmarks than that.
  Snapshot snapshot;
  ekf.filter().fillSnapshot(snapshot);
  int permanent = 0;
  for (const auto& l : snapshot.landmarks) permanent += l.permanent ? 1 : 0;
  EXPECT_GE(permanent, 6);
  EXPECT_LE(permanent, 8);
}

TEST(SlamRunner, ScansCloserThanTheUpdateIntervalGiveTheirCornersOnce) {
  const std::vector<Wall> walls = {{{0, 0}, {6, 0}}, {{6, 0}, {6, 4}}, {{6, 4}, {0, 4}}, {{0, 4}, {0, 0}}};
  std::mt19937_64 rng(4);
  const Pose2 pose(1.5, 1.0, 0.6);  // looking into the room's far corner
  SlamRunOptions options = defaults();
  options.scan_update_interval_s = 0.2;
  SlamRunner runner(options, pose, false);
  // Ten scans at 30 Hz, then one 0.25 s after the last one used.
  for (int k = 0; k < 10; ++k) {
    runner.process(RangeScanEvent{at(k / 30.0), testing::castScan(walls, pose, testing::denseLayout(), 0.01, 0.0, rng, false)});
  }
  EXPECT_EQ(runner.counts().scans, 10u);
  const std::size_t sets_at_30hz = runner.counts().observation_sets;
  runner.process(RangeScanEvent{at(9 / 30.0 + 0.25), testing::castScan(walls, pose, testing::denseLayout(), 0.01, 0.0, rng, false)});
  // Of the ten, the first and the first one 0.2 s after it; then the late one.
  EXPECT_EQ(sets_at_30hz, 2u);
  EXPECT_EQ(runner.counts().observation_sets, 3u);
}

TEST(SlamRunner, TruthNeverReachesTheFilter) {
  SlamRunner runner(defaults(), Pose2(), false);
  runner.process(GroundTruthPose{at(1.0), Pose2(5.0, 5.0, 1.0)});
  EXPECT_TRUE(runner.filter().pose().isApprox(Pose2()));
  EXPECT_EQ(runner.truth().size(), 1u);
  EXPECT_TRUE(runner.trajectory().empty());
}

TEST(SlamRunner, HeldVelocityIsIntegratedUntilTheNextEvent) {
  SlamRunOptions options = defaults();
  options.filter = "deadreckon";
  SlamRunner runner(options, Pose2(), false);
  runner.process(VelocityOdometry{at(0.0), 0.5, 0.0});
  runner.process(HeadingMeasurement{at(2.0), 0.0, 0.0});
  EXPECT_NEAR(runner.filter().pose().x(), 1.0, 1e-9);
}

TEST(SlamRunner, DelayedVelocitiesTakeEffectAfterTheActuatorLag) {
  SlamRunOptions options = defaults();
  options.filter = "deadreckon";
  options.velocity_delay_s = 0.5;
  SlamRunner runner(options, Pose2(), false);
  runner.process(VelocityOdometry{at(0.0), 1.0, 0.0});
  runner.process(HeadingMeasurement{at(0.4), 0.0, 0.0});
  EXPECT_NEAR(runner.filter().pose().x(), 0.0, 1e-12);  // not moving yet
  runner.process(VelocityOdometry{at(1.0), 0.0, 0.0});   // stop, from t = 1.5 on
  runner.process(HeadingMeasurement{at(1.2), 0.0, 0.0});
  EXPECT_NEAR(runner.filter().pose().x(), 0.7, 1e-9);
  runner.process(HeadingMeasurement{at(3.0), 0.0, 0.0});
  EXPECT_NEAR(runner.filter().pose().x(), 1.0, 1e-9);  // 1 m/s held for exactly 1 s
  options.velocity_delay_s = -0.1;
  EXPECT_THROW(SlamRunner(options, Pose2(), false), std::invalid_argument);
}

TEST(SlamRunner, AVelocityChangeAddsTheErrorOfItsTiming) {
  // Start turning at 1 rad/s at t = 1 s: the heading variance at t = 2 s grows by exactly
  // (sigma * 1 rad/s)^2 over the same run without timing error (heading variances add).
  const auto headingVariance = [](double timing_sigma_s) {
    SlamRunOptions options = defaults();
    options.filter = "deadreckon";
    options.velocity_timing_sigma_s = timing_sigma_s;
    SlamRunner runner(options, Pose2(), false);
    runner.process(VelocityOdometry{at(0.0), 0.0, 0.0});
    runner.process(VelocityOdometry{at(1.0), 0.0, 1.0});
    runner.process(VelocityOdometry{at(1.5), 0.0, 1.0});  // no change: nothing added
    runner.process(LandmarkSightings{at(2.0), {}});
    EXPECT_NEAR(runner.filter().pose().theta(), 1.0, 1e-9);
    return runner.filter().poseCovariance()(2, 2);
  };
  EXPECT_NEAR(headingVariance(0.1) - headingVariance(0.0), 0.01, 1e-12);
  SlamRunOptions options = defaults();
  options.velocity_timing_sigma_s = -0.1;
  EXPECT_THROW(SlamRunner(options, Pose2(), false), std::invalid_argument);
}

// A vehicle commanded in turning pulses whose actuators follow `lag_s` late, sighting eight
// known landmarks at 5 Hz; FastSLAM with per-particle lags estimates the lag.
double estimatedVelocityLag(double lag_s, std::uint64_t seed) {
  SlamRunOptions options = defaults();
  options.filter = "fastslam";
  options.fastslam.particles = 300;
  options.fastslam.seed = seed;
  options.fastslam.velocity_lag_sigma_s = 0.15;
  SlamRunner runner(options, Pose2(), true);
  const std::vector<Eigen::Vector2d> landmarks = {{3, 0}, {3, 3}, {0, 3}, {-3, 3}, {-3, 0}, {-3, -3}, {0, -3}, {3, -3}};
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::normal_distribution<double> n(0.0, 1.0);
  Pose2 truth;
  const double dt = 0.01;
  double commanded_w = 0.0;
  std::vector<double> commands;  // the yaw rate commanded at each step
  for (int step = 0; step < 6000; ++step) {
    const double t = step * dt;
    const double w = (step / 100) % 2 == 0 ? 0.8 : -0.8;  // pulses of 1 s
    commands.push_back(w);
    if (w != commanded_w || step % 10 == 0) runner.process(VelocityOdometry{at(t), 0.2, w});
    commanded_w = w;
    // The vehicle turns as it was commanded lag_s ago.
    const auto lagged = static_cast<long>(step) - std::lround(lag_s / dt);
    const double actual_w = lagged >= 0 ? commands[static_cast<std::size_t>(lagged)] : 0.0;
    truth = truth * incrementFromVelocity(0.2, actual_w, dt, OdometryNoise{}).delta;
    if (step % 20 == 19) {
      LandmarkSightings set{at(t + dt), {}};
      for (std::size_t id = 0; id < landmarks.size(); ++id) {
        const Eigen::Vector2d rb = predictRangeBearing(truth, landmarks[id]);
        if (std::abs(rb.y()) > 1.2) continue;
        set.sightings.push_back({rb.x() + 0.02 * n(rng), wrapAngle(rb.y() + 0.005 * n(rng)), static_cast<int>(id)});
      }
      runner.process(set);
    }
  }
  const auto* fast_slam = dynamic_cast<const FastSlam*>(&runner.filter());
  return fast_slam != nullptr ? fast_slam->meanVelocityLag() : std::nan("");
}

TEST(SlamRunner, FastSlamEstimatesTheActuatorLagOfCommandedVelocities) {
  EXPECT_NEAR(estimatedVelocityLag(0.15, 1), 0.15, 0.03);
  EXPECT_NEAR(estimatedVelocityLag(0.0, 2), 0.0, 0.03) << "no lag, none found";
}

TEST(SlamRunner, MatchedDenseScansReplaceOdometryThatDrifts) {
  const auto events = roomTrial(5);
  SlamRunOptions options = defaults();
  options.filter = "deadreckon";
  SlamRunner matched(options, Pose2(1.0, 0.8, 0.0), false);
  options.scan_matching = false;
  SlamRunner odometry(options, Pose2(1.0, 0.8, 0.0), false);
  for (const auto& e : events) {
    matched.process(e);
    odometry.process(e);
  }
  const std::size_t scans = matched.counts().scans;
  EXPECT_GE(matched.counts().scans_matched, scans - 1 - scans / 20);
  EXPECT_EQ(matched.counts().scans_matched + matched.counts().scan_matches_refused, scans - 1);
  EXPECT_EQ(odometry.counts().scans_matched, 0u);
  const TrajectoryMetrics m_matched = evaluateTrajectory(matched.trajectory(), matched.truth());
  const TrajectoryMetrics m_odometry = evaluateTrajectory(odometry.trajectory(), odometry.truth());
  ASSERT_TRUE(m_matched.final_error_m && m_odometry.final_error_m);
  // Odometry 3 % long and 3 % short in its turns: the matched scans keep the track in the room.
  EXPECT_LT(*m_matched.max_error_m, 0.2);
  std::printf("matched dead reckoning: max %.3f m, final %.3f m, NEES %.2f; odometry: max %.3f m\n", *m_matched.max_error_m,
              *m_matched.final_error_m, m_matched.nees_mean.value_or(-1.0), *m_odometry.max_error_m);
  EXPECT_LT(*m_matched.max_error_m * 5.0, *m_odometry.max_error_m)
      << "matched " << *m_matched.max_error_m << " m vs odometry " << *m_odometry.max_error_m << " m";
  ASSERT_TRUE(m_matched.nees_mean);
  EXPECT_LT(*m_matched.nees_mean, 9.35);  // the upper end of the 95 % band for 3 degrees of freedom
}

TEST(SlamRunner, OdometryWaitsForTheNextDenseScan) {
  const std::vector<Wall> walls = {{{0, 0}, {6, 0}}, {{6, 0}, {6, 4}}, {{6, 4}, {0, 4}}, {{0, 4}, {0, 0}}};
  std::mt19937_64 rng(6);
  SlamRunOptions options = defaults();
  options.filter = "deadreckon";
  const Pose2 start(1.5, 1.0, 0.3);
  SlamRunner runner(options, start, false);
  // Before any dense scan, odometry moves the estimate as it comes.
  runner.process(PoseDeltaOdometry{at(0.5), Pose2(0.1, 0.0, 0.0)});
  EXPECT_NEAR(runner.filter().pose().x(), start.x() + 0.1 * std::cos(0.3), 1e-9);
  const Pose2 first = start * Pose2(0.1, 0.0, 0.0);
  runner.process(RangeScanEvent{at(0.5), testing::castScan(walls, first, testing::denseLayout(), 0.01, 0.0, rng, false)});
  const std::size_t rows = runner.trajectory().size();
  // Then it is held: no new row and no motion until the scan, which moves by the match. The
  // odometry reports 0.3 m for a true 0.25 m.
  runner.process(PoseDeltaOdometry{at(1.0), Pose2(0.3, 0.0, 0.0)});
  EXPECT_EQ(runner.trajectory().size(), rows);
  EXPECT_TRUE(runner.filter().pose().isApprox(first, 1e-9));
  const Pose2 second = first * Pose2(0.25, 0.0, 0.0);
  runner.process(RangeScanEvent{at(1.0), testing::castScan(walls, second, testing::denseLayout(), 0.01, 0.0, rng, false)});
  ASSERT_TRUE(runner.lastScanMatch() && runner.lastScanMatch()->matched());
  EXPECT_EQ(runner.trajectory().size(), rows + 1);
  EXPECT_NEAR((runner.filter().pose().translation() - second.translation()).norm(), 0.0, 0.02);
  // A scan with no odometry before it: the match alone.
  const Pose2 third = second * Pose2(0.2, 0.05, 0.05);
  runner.process(RangeScanEvent{at(1.5), testing::castScan(walls, third, testing::denseLayout(), 0.01, 0.0, rng, false)});
  EXPECT_NEAR((runner.filter().pose().translation() - third.translation()).norm(), 0.0, 0.02);
  EXPECT_NEAR(runner.filter().pose().theta(), third.theta(), degreesToRadians(0.5));
}

TEST(SlamRunner, OdometryWithoutNoiseIsAPriorTheMatchCanUse) {
  const std::vector<Wall> walls = {{{0, 0}, {6, 0}}, {{6, 0}, {6, 4}}, {{6, 4}, {0, 4}}, {{0, 4}, {0, 0}}};
  std::mt19937_64 rng(8);
  SlamRunOptions options = defaults();
  options.filter = "deadreckon";
  options.odometry = OdometryNoise{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Pose2 start(1.5, 1.0, 0.3);
  SlamRunner runner(options, start, false);
  runner.process(RangeScanEvent{at(0.5), testing::castScan(walls, start, testing::denseLayout(), 0.01, 0.0, rng, false)});
  runner.process(PoseDeltaOdometry{at(1.0), Pose2(0.2, 0.0, 0.0)});
  runner.process(RangeScanEvent{at(1.0), testing::castScan(walls, start * Pose2(0.2, 0.0, 0.0), testing::denseLayout(),
                                                             0.01, 0.0, rng, false)});
  ASSERT_TRUE(runner.lastScanMatch());
  EXPECT_TRUE(runner.lastScanMatch()->matched()) << scanMatchStatusName(runner.lastScanMatch()->status);
  EXPECT_TRUE(runner.filter().pose().isApprox(start * Pose2(0.2, 0.0, 0.0), 1e-4));
}

TranslationOdometry visualOdometry(double t, const Eigen::Vector2d& delta_m, std::optional<double> rotation_rad) {
  TranslationOdometry vo{at(t)};
  vo.delta_m = delta_m;
  vo.covariance_m2 = Eigen::Matrix2d::Identity() * 1e-8;
  vo.rotation_rad = rotation_rad;
  vo.rotation_variance_rad2 = rotation_rad ? 1e-6 : 0.0;
  return vo;
}

TEST(SlamRunner, VisualOdometryWithATurnPredictsTheTurn) {
  const Pose2 start(1.0, 1.0, 0.5);
  for (const char* filter : {"ekf", "fastslam", "deadreckon"}) {
    SlamRunOptions options = defaults();
    options.filter = filter;
    SlamRunner runner(options, start, false);
    const double before = runner.filter().poseCovariance()(2, 2);
    runner.process(visualOdometry(0.1, {0.01, 0.0}, 0.05));
    const Pose2 expected = start * Pose2(0.01 * std::cos(0.05), 0.01 * std::sin(0.05), 0.05);
    EXPECT_NEAR(runner.filter().pose().theta(), 0.55, 2e-3) << filter;
    EXPECT_NEAR((runner.filter().pose().translation() - expected.translation()).norm(), 0.0, 2e-3) << filter;
    if (std::string(filter) != "fastslam") {  // exact for the Gaussian filters
      EXPECT_NEAR(runner.filter().pose().theta(), 0.55, 1e-12) << filter;
      EXPECT_NEAR((runner.filter().pose().translation() - expected.translation()).norm(), 0.0, 1e-12) << filter;
      EXPECT_NEAR(runner.filter().poseCovariance()(2, 2), before + 1e-6, 1e-12) << filter;
    }
  }
  // The seed's mode keeps the compass as the heading and leaves the measured turn aside.
  SlamRunOptions options = defaults();
  options.compass_use = CompassUse::kControl;
  SlamRunner control(options, start, false);
  control.process(HeadingMeasurement{at(0.05), 0.9, 0.0});
  control.process(visualOdometry(0.1, {0.01, 0.0}, 0.05));
  EXPECT_NEAR(control.filter().pose().theta(), 0.9, 1e-12);
}

TEST(SlamRunner, ACompassReadingOutsideTheGateIsRefusedAndCounted) {
  SlamRunOptions options = defaults();
  options.compass_window_s = 1.0;
  options.compass_shared_sigma_rad = 0.0;
  options.compass_gate_probability = 0.99;
  const Pose2 start(1.0, 1.0, 0.5);
  SlamRunner runner(options, start, false);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> noise(0.0, options.compass_sigma_rad);
  double t = 0.0;
  // Straight visual odometry at 40 Hz and the compass at 20 Hz, reading compass_offset_rad off.
  const auto drive = [&](double seconds, double compass_offset_rad) {
    for (const double end = t + seconds; t < end - 1e-9; t += 0.05) {
      runner.process(visualOdometry(t + 0.01, {0.001, 0.0}, 0.0));
      runner.process(visualOdometry(t + 0.03, {0.001, 0.0}, 0.0));
      runner.process(HeadingMeasurement{at(t + 0.04), 0.5 + compass_offset_rad + noise(rng), 0.0});
    }
  };
  drive(3.0, 0.2);
  EXPECT_EQ(runner.counts().headings, 60u);
  EXPECT_GE(runner.counts().headings_refused, 40u);  // every reading of the closed windows
  EXPECT_NEAR(runner.filter().pose().theta(), 0.5, 1e-3) << "the disturbed compass did not move the heading";
  // A compass within the heading's uncertainty (which grew meanwhile) is taken.
  const std::size_t refused = runner.counts().headings_refused;
  drive(3.0, 0.02);
  EXPECT_LE(runner.counts().headings_refused, refused + 21) << "at most the window open across the change";
  EXPECT_NEAR(runner.filter().pose().theta(), 0.52, 6e-3);
}

TEST(SlamRunner, ACompassRefusedForLongerThanItsSharedErrorHoldsBringsBackALostHeading) {
  // The filter believes its heading (0.5 rad) to a few degrees, but the vehicle heads 0.9 rad
  // (a turn the odometry missed); the compass reads 0.9. With the defaults (5 s windows, a
  // shared error of 0.055 rad holding for 30 s) the compass is first refused as disturbed;
  // once it has been refused for longer than a disturbance holds, the filter is taken to be
  // the one that is off: its pose uncertainty widened, the heading pulled to the compass.
  for (const char* filter : {"ekf", "fastslam"}) {
    SlamRunOptions options = defaults();
    options.filter = filter;
    ASSERT_DOUBLE_EQ(options.compass_shared_time_s, 30.0);
    ASSERT_DOUBLE_EQ(options.compass_window_s, 5.0);
    SlamRunner runner(options, Pose2(1.0, 1.0, 0.5), false);
    std::mt19937_64 rng(20);
    std::normal_distribution<double> noise(0.0, options.compass_sigma_rad);
    double t = 0.0;
    const auto drive = [&](double seconds) {
      for (const double end = t + seconds; t < end - 1e-9; t += 0.05) {
        runner.process(visualOdometry(t + 0.01, {0.001, 0.0}, 0.0));
        runner.process(visualOdometry(t + 0.03, {0.001, 0.0}, 0.0));
        runner.process(HeadingMeasurement{at(t + 0.04), 0.9 + noise(rng), 0.0});
      }
    };
    drive(30.0);
    EXPECT_NEAR(runner.filter().pose().theta(), 0.5, 0.01) << filter << ": refused while a disturbance may hold";
    EXPECT_GE(runner.counts().headings_refused, 500u) << filter;
    EXPECT_EQ(runner.counts().compass_recoveries, 0u) << filter;
    const double variance_before = runner.filter().poseCovariance()(2, 2);
    drive(40.0);
    EXPECT_EQ(runner.counts().compass_recoveries, 1u) << filter;
    EXPECT_NEAR(runner.filter().pose().theta(), 0.9, 0.1) << filter << ": the lost heading came back";
    EXPECT_GT(runner.filter().poseCovariance()(2, 2), variance_before) << filter << ": it believes it less";
  }
}

TEST(SlamRunner, AutoMakesTheCompassTheControlOnlyForVisualOdometryWithoutATurn) {
  SlamRunOptions options = defaults();
  options.compass_window_s = 0.0;
  const Pose2 start(1.0, 1.0, 0.5);
  SlamRunner translations(options, start, false);
  translations.process(visualOdometry(0.0, {0.001, 0.0}, std::nullopt));
  translations.process(HeadingMeasurement{at(0.02), 0.9, 0.0});
  translations.process(visualOdometry(0.03, {0.001, 0.0}, std::nullopt));
  EXPECT_NEAR(translations.filter().pose().theta(), 0.9, 1e-12) << "the seed's model: the compass is the heading";
  EXPECT_EQ(translations.counts().headings_refused, 0u);

  SlamRunner with_turns(options, start, false);
  with_turns.process(visualOdometry(0.0, {0.001, 0.0}, 0.0));
  with_turns.process(HeadingMeasurement{at(0.02), 0.9, 0.0});
  with_turns.process(visualOdometry(0.03, {0.001, 0.0}, 0.0));
  EXPECT_NEAR(with_turns.filter().pose().theta(), 0.5, 1e-12) << "0.4 rad off: refused";
  EXPECT_EQ(with_turns.counts().headings_refused, 1u);
}

// Visual odometry that drops its reference in a turn loses the turn of the refused frames: 30
// increments of 1 degree at 30 Hz, a quarter of a second with none (8 frames, 8 degrees turned
// and in no increment), 30 more. The late increment carries the turn the vehicle would have
// made at its recent rate, so the heading's uncertainty covers what was lost.
TEST(SlamRunner, AVisualOdometryGapInATurnWidensTheHeadingByTheTurnItMayHaveMissed) {
  const double step = degreesToRadians(1.0);
  const double frame_s = 1.0 / 30.0;
  for (const char* filter : {"ekf", "fastslam", "deadreckon"}) {
    SlamRunOptions options = defaults();
    options.filter = filter;
    const Pose2 start(1.0, 1.0, 0.0);
    SlamRunner runner(options, start, false);
    double t = 0.0;
    double true_heading = 0.0;
    const auto turn = [&](int frames) {
      for (int k = 0; k < frames; ++k) {
        t += frame_s;
        true_heading += step;
        runner.process(visualOdometry(t, {0.0, 0.0}, step));
      }
    };
    turn(30);
    const double sigma_before = std::sqrt(runner.filter().poseCovariance()(2, 2));
    t += 8 * frame_s;  // refused frames: the vehicle turns, no increment says so
    true_heading += 8 * step;
    turn(30);
    const double error = std::abs(wrapAngle(runner.filter().pose().theta() - (start.theta() + true_heading)));
    const double sigma = std::sqrt(runner.filter().poseCovariance()(2, 2));
    // The particles' mean moves by their draws of the added turn: a few hundredths of a radian.
    const double tolerance = std::string(filter) == "fastslam" ? 0.05 : 0.01;
    EXPECT_NEAR(error, 8 * step, tolerance) << filter << ": the lost turn is not guessed back";
    EXPECT_LT(sigma_before, 0.02) << filter;
    EXPECT_LT(error, 2.0 * sigma) << filter << ": heading sigma " << sigma << " rad covers the lost turn";
    EXPECT_LT(sigma, 0.25) << filter << ": about the turn of the gap, 0.14 rad, not more";
  }
}

// The same stream without the gap: increments at the usual interval add nothing.
TEST(SlamRunner, VisualOdometryAtItsUsualIntervalAddsNoGapUncertainty) {
  OdometryGap gap;
  for (int k = 0; k < 20; ++k) {
    EXPECT_TRUE(gap.add(1.0 / 30.0, Eigen::Vector2d(0.002, 0.0), 0.01).isZero()) << k;
  }
  EXPECT_NEAR(gap.interval(), 1.0 / 30.0, 1e-12);
  EXPECT_NEAR(gap.speedMps(), 0.06, 1e-9);
  EXPECT_NEAR(gap.yawRateRadps(), 0.3, 1e-9);
  // A dropped frame's increment (twice the interval): the motion of one interval, one sigma.
  const Eigen::Matrix3d late = gap.add(2.0 / 30.0, Eigen::Vector2d(0.004, 0.0), 0.02);
  EXPECT_NEAR(std::sqrt(late(0, 0)), 0.002, 1e-9);
  EXPECT_NEAR(std::sqrt(late(1, 1)), 0.002, 1e-9);
  EXPECT_NEAR(std::sqrt(late(2, 2)), 0.01, 1e-9);
  EXPECT_EQ(late(0, 1), 0.0);
  // ... and it changes neither the rates nor the usual interval.
  EXPECT_NEAR(gap.speedMps(), 0.06, 1e-9);
  EXPECT_NEAR(gap.interval(), 1.0 / 30.0, 1e-12);
  // Nothing to judge before a few intervals, nor for a non-positive one.
  OdometryGap fresh;
  EXPECT_TRUE(fresh.add(0.0, Eigen::Vector2d(0.1, 0.0), 0.1).isZero());
  EXPECT_TRUE(fresh.add(1.0 / 30.0, Eigen::Vector2d(0.002, 0.0), 0.0).isZero());
  EXPECT_TRUE(fresh.add(1.0, Eigen::Vector2d(0.002, 0.0), 0.0).isZero());
}

// A laser-line rangefinder's corner: its range sigma grows with range^2 by the mounting's
// relative range error; the bearing keeps the corner's own and the position noise.
TEST(SlamRunner, ARangefinderCornerCarriesTheRangeErrorOfItsMounting) {
  const Eigen::Matrix2d own = Eigen::Vector2d(1e-6, 4e-6).asDiagonal();
  for (const double range : {0.5, 1.0, 2.0, 3.0}) {
    const Eigen::Matrix2d c = cornerObservationCovariance(own, range, 0.05, 0.01);
    const double scale_sigma = 0.01 * range * range;
    EXPECT_NEAR(c(0, 0), 1e-6 + 0.05 * 0.05 + scale_sigma * scale_sigma, 1e-15) << range;
    EXPECT_NEAR(c(1, 1), 4e-6 + 0.05 * 0.05 / (range * range), 1e-15) << range;
    EXPECT_EQ(c(0, 1), 0.0);
  }
  // 9 cm at 3 m: larger than the 5 cm position noise there, smaller at 1 m.
  EXPECT_GT(cornerObservationCovariance(own, 3.0, 0.05, 0.01)(0, 0),
            2.0 * cornerObservationCovariance(own, 3.0, 0.05, 0.0)(0, 0));
  EXPECT_LT(cornerObservationCovariance(own, 1.0, 0.05, 0.01)(0, 0),
            1.05 * cornerObservationCovariance(own, 1.0, 0.05, 0.0)(0, 0));
  // The default is the mounting of the README's reasoning: 1e-3 rad over a 0.1 m baseline.
  EXPECT_DOUBLE_EQ(defaults().rangefinder_range_error_per_m, 0.01);
}

// Dense scans (a lidar) do not get the rangefinder's range error: the corners of a dense scan
// are the same with any rangefinder_range_error_per_m.
TEST(SlamRunner, DenseScanCornersDoNotCarryTheRangefinderRangeError) {
  const auto walls = testing::rectangularRoom(6.0, 4.0);
  const Pose2 pose(1.5, 1.0, 0.6);
  std::mt19937_64 rng(5);
  const RangeScan scan = testing::castScan(walls, pose, testing::denseLayout(), 0.01, 0.0, rng, false);
  SlamRunOptions options = defaults();
  options.scan_matching = false;
  SlamRunner plain(options, pose, false);
  options.rangefinder_range_error_per_m = 0.2;
  SlamRunner with_error(options, pose, false);
  plain.process(RangeScanEvent{at(0.0), scan});
  with_error.process(RangeScanEvent{at(0.0), scan});
  ASSERT_GT(plain.filter().landmarkCount(), 0);
  ASSERT_EQ(plain.filter().landmarkCount(), with_error.filter().landmarkCount());
  Snapshot a;
  Snapshot b;
  plain.filter().fillSnapshot(a);
  with_error.filter().fillSnapshot(b);
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    EXPECT_EQ(a.landmarks[i].covariance_m2, b.landmarks[i].covariance_m2) << i;
  }
}

}  // namespace
}  // namespace tankside::core
