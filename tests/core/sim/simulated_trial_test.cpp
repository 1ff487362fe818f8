#include "tankside/core/sim/simulated_trial.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim_test_scenarios.h"
#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

// The clean simulator: these tests count events and compare against exact geometry.
SimOptions quickOptions(std::uint64_t seed = 1) {
  SimOptions options = SimOptions::clean();
  options.seed = seed;
  options.floor.texel_m = 0.002;  // a coarser floor keeps the tests quick
  options.downward.height_above_floor_m = 0.8;  // and matches it at 2 mm per pixel
  return options;
}

std::map<std::string, int> countKinds(const std::vector<TrialEvent>& events) {
  std::map<std::string, int> counts;
  for (const auto& e : events) ++counts[eventKindName(e.event)];
  return counts;
}

TEST(SimulatedTrial, ProducesEveryStreamAtItsRateInCaptureOrder) {
  SimulatedTrial trial(test::bundledScenario("paper-room"), quickOptions());
  const std::vector<TrialEvent> events = trial.runUntil(Stamp::fromSeconds(2.0));
  const auto counts = countKinds(events);
  EXPECT_EQ(counts.at("truth_landmark"), 4);
  EXPECT_EQ(counts.at("truth"), 201);
  EXPECT_EQ(counts.at("heading"), 41);
  EXPECT_EQ(counts.at("forward_frame"), 61);
  EXPECT_EQ(counts.at("downward_frame"), 61);
  std::map<std::string, std::uint64_t> next_sequence;
  for (std::size_t i = 1; i < events.size(); ++i) {
    EXPECT_LE(headerOf(events[i - 1].event).capture, headerOf(events[i].event).capture) << i;
  }
  for (const auto& e : events) {
    const std::string kind = eventKindName(e.event);
    EXPECT_EQ(headerOf(e.event).sequence, next_sequence[kind]++) << kind;
    EXPECT_EQ(std::holds_alternative<ForwardFrame>(e.event), e.forward_truth.has_value());
    EXPECT_EQ(std::holds_alternative<DownwardFrame>(e.event), e.downward_truth.has_value());
  }
  const auto first_frame = std::find_if(events.begin(), events.end(), [](const TrialEvent& e) {
    return std::holds_alternative<ForwardFrame>(e.event);
  });
  ASSERT_NE(first_frame, events.end());
  const auto& frame = std::get<ForwardFrame>(first_frame->event);
  EXPECT_EQ(frame.image_bgr.size(), cv::Size(640, 480));
  EXPECT_EQ(frame.image_bgr.type(), CV_8UC3);
}

TEST(SimulatedTrial, LandmarkTruthIsTheRoomCorners) {
  SimulatedTrial trial(test::bundledScenario("paper-room"), quickOptions());
  std::vector<Eigen::Vector2d> corners;
  while (auto e = trial.next()) {
    if (!std::holds_alternative<GroundTruthLandmark>(e->event)) break;
    corners.push_back(std::get<GroundTruthLandmark>(e->event).position_m);
  }
  ASSERT_EQ(corners.size(), 4u);
  double area = 0.0;
  for (std::size_t i = 0; i < 4; ++i) area += cross2(corners[i], corners[(i + 1) % 4]);
  EXPECT_NEAR(std::abs(area) / 2, 3.5 * 3.0, 1e-9);
}

TEST(SimulatedTrial, SameSeedIsBitIdenticalAndAnotherSeedDiffers) {
  auto run = [](std::uint64_t seed) {
    SimulatedTrial trial(test::bundledScenario("l-tank"), quickOptions(seed));
    return trial.runUntil(Stamp::fromSeconds(0.5));
  };
  const auto a = run(3);
  const auto b = run(3);
  const auto c = run(4);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  bool frames_differ = false;
  bool floor_differs = false;
  bool headings_differ = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].event.index(), b[i].event.index());
    EXPECT_EQ(headerOf(a[i].event).capture, headerOf(b[i].event).capture);
    if (const auto* fa = std::get_if<ForwardFrame>(&a[i].event)) {
      const auto& fb = std::get<ForwardFrame>(b[i].event);
      const auto& fc = std::get<ForwardFrame>(c[i].event);
      EXPECT_EQ(cv::norm(fa->image_bgr, fb.image_bgr, cv::NORM_INF), 0.0) << "frame " << i;
      frames_differ = frames_differ || cv::norm(fa->image_bgr, fc.image_bgr, cv::NORM_L1) > 0.0;
      EXPECT_EQ(a[i].forward_truth->depth_m, b[i].forward_truth->depth_m);
    }
    if (const auto* da = std::get_if<DownwardFrame>(&a[i].event)) {
      const auto& db = std::get<DownwardFrame>(b[i].event);
      const auto& dc = std::get<DownwardFrame>(c[i].event);
      EXPECT_EQ(cv::norm(da->image, db.image, cv::NORM_INF), 0.0) << "frame " << i;
      floor_differs = floor_differs || cv::norm(da->image, dc.image, cv::NORM_L1) > 0.0;
    }
    if (const auto* ha = std::get_if<HeadingMeasurement>(&a[i].event)) {
      EXPECT_EQ(ha->heading_rad, std::get<HeadingMeasurement>(b[i].event).heading_rad);
      headings_differ = headings_differ || ha->heading_rad != std::get<HeadingMeasurement>(c[i].event).heading_rad;
    }
    if (const auto* ta = std::get_if<GroundTruthPose>(&a[i].event)) {
      EXPECT_TRUE(ta->world_from_body.isApprox(std::get<GroundTruthPose>(b[i].event).world_from_body, 0.0));
    }
  }
  EXPECT_TRUE(frames_differ);
  EXPECT_TRUE(floor_differs);
  EXPECT_TRUE(headings_differ);
}

TEST(SimulatedTrial, PaperRoomLoopReturnsNearItsStart) {
  SimOptions options = quickOptions();
  options.forward_enabled = false;  // the route only: no need to render
  options.downward_enabled = false;
  const Scenario room = test::bundledScenario("paper-room");
  SimulatedTrial trial(room, options);
  std::vector<double> closest(room.waypoints_m.size(), 1e9);
  Pose2 last;
  while (auto e = trial.next()) {
    if (const auto* truth = std::get_if<GroundTruthPose>(&e->event)) {
      last = truth->world_from_body;
      for (std::size_t w = 0; w < closest.size(); ++w) {
        closest[w] = std::min(closest[w], (last.translation() - room.waypoints_m[w]).norm());
      }
    }
  }
  EXPECT_TRUE(trial.routeFinished()) << "the loop fits in the scenario's duration";
  for (std::size_t w = 0; w < closest.size(); ++w) EXPECT_LT(closest[w], 0.16) << "waypoint " << w;
  EXPECT_LT((last.translation() - room.start.translation()).norm(), 0.4);
  EXPECT_GT(trial.distanceTravelledM(), 7.0);
  EXPECT_GE(room.duration_s, 120.0);
  EXPECT_LE(room.duration_s, 180.0);
}

// The loop closure of the seed paper's trial: back at its start, the vehicle faces the corner
// it saw first, within the forward camera's view (25 degrees either side of its axis, less
// than its half field of view) and the rangefinder's reach, after a lap without it.
TEST(SimulatedTrial, PaperRoomLoopSeesItsFirstCornerAgain) {
  SimOptions options = quickOptions();
  options.forward_enabled = false;  // the route only: no need to render
  options.downward_enabled = false;
  SimulatedTrial trial(test::bundledScenario("paper-room"), options);
  std::vector<Eigen::Vector2d> corners;
  std::vector<std::pair<double, Pose2>> poses;
  while (auto e = trial.next()) {
    if (const auto* corner = std::get_if<GroundTruthLandmark>(&e->event)) corners.push_back(corner->position_m);
    if (const auto* truth = std::get_if<GroundTruthPose>(&e->event)) {
      poses.emplace_back(truth->header.capture.seconds(), truth->world_from_body);
    }
  }
  const auto inView = [&](const Pose2& pose, const Eigen::Vector2d& corner) {
    const Eigen::Vector2d camera = pose.transformFrom(Eigen::Vector2d(options.forward.offset_x_m, 0.0));
    const Eigen::Vector2d d = corner - camera;
    const double bearing = wrapAngle(std::atan2(d.y(), d.x()) - pose.theta());
    return std::abs(bearing) < degreesToRadians(25.0) && d.norm() > 0.5 && d.norm() < 4.0;
  };
  ASSERT_EQ(corners.size(), 4u);
  ASSERT_FALSE(poses.empty());
  std::vector<std::size_t> first;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    if (inView(poses.front().second, corners[c])) first.push_back(c);
  }
  ASSERT_EQ(first.size(), 1u) << "one corner in view at the start";
  const Eigen::Vector2d corner = corners[first.front()];
  double out_of_view_s = 0.0;  // the longest stretch without it
  double again_s = 0.0;        // in view after that stretch
  double since = poses.front().first;
  double previous_t = poses.front().first;
  bool was_in_view = true;
  for (const auto& [t, pose] : poses) {
    const bool now = inView(pose, corner);
    if (!now && was_in_view) since = t;
    if (now && !was_in_view) out_of_view_s = std::max(out_of_view_s, t - since);
    if (now && out_of_view_s > 60.0) again_s += t - previous_t;
    was_in_view = now;
    previous_t = t;
  }
  EXPECT_GT(out_of_view_s, 60.0) << "the lap takes it out of view";
  EXPECT_GT(again_s, 10.0) << "seen again for seconds at the end of the lap";
}

TEST(SimulatedTrial, EveryBundledRouteIsDrivable) {
  for (const char* name : {"l-tank", "pool", "cistern"}) {
    SimOptions options = quickOptions();
    options.forward_enabled = false;
    options.downward_enabled = false;
    SimulatedTrial trial(test::bundledScenario(name), options);
    while (trial.next()) {
    }
    EXPECT_TRUE(trial.routeFinished()) << name;
  }
}

TEST(SimulatedTrial, FrameTruthMatchesTheTruthStream) {
  SimulatedTrial trial(test::bundledScenario("paper-room"), quickOptions());
  const auto events = trial.runUntil(Stamp::fromSeconds(12.0));
  std::optional<Pose2> previous;
  int frames = 0;
  for (const auto& e : events) {
    if (!e.downward_truth) continue;
    const DownwardFrameTruth& t = *e.downward_truth;
    if (previous) {
      // Straight ahead at the start: the floor slides down the image.
      const Pose2 delta = previous->between(t.world_from_body);
      EXPECT_NEAR(t.shift.dv_px, delta.x() / t.m_per_px, 0.05);
      ++frames;
    }
    previous = t.world_from_body;
  }
  EXPECT_GT(frames, 300);
  const auto forward = std::find_if(events.rbegin(), events.rend(), [](const TrialEvent& e) { return e.forward_truth.has_value(); });
  ASSERT_NE(forward, events.rend());
  // Heading +x from (0.6, 0.6) towards (2.9, 0.6): the wall x = 3.5 is ahead.
  const ForwardFrameTruth& ft = *forward->forward_truth;
  const double expected = 3.5 - ft.world_from_body.x() - trial.options().forward.offset_x_m;
  EXPECT_NEAR(ft.depth_m[320], expected, 0.05);
}

TEST(SimulatedTrial, PilotCommandsDriveTheVehicleAndTimeOut) {
  SimOptions options = quickOptions();
  options.control = SimControl::kPilot;
  options.forward_enabled = false;
  options.downward_enabled = false;
  SimulatedTrial trial(test::bundledScenario("pool"), options);
  trial.runUntil(Stamp::fromSeconds(1.0));
  EXPECT_NEAR(trial.vehicle().surge_mps, 0.0, 1e-12) << "no command, no thrust";
  PilotCommand command;
  command.surge = 1.0;
  double x_before = trial.vehicle().world_from_body.x();
  for (int i = 0; i < 50; ++i) {  // a pilot sending commands at 10 Hz for 5 s
    trial.setPilotCommand(command);
    trial.runUntil(Stamp::fromSeconds(1.0 + 0.1 * (i + 1)));
  }
  EXPECT_GT(trial.vehicle().world_from_body.x() - x_before, 0.5);
  EXPECT_GT(trial.vehicle().surge_mps, 0.9 * options.vehicle.max_surge_mps);
  trial.runUntil(Stamp::fromSeconds(12.0));  // the pilot went quiet
  EXPECT_LT(trial.vehicle().surge_mps, 0.01);
}

TEST(SimulatedTrial, EndsAtTheDuration) {
  SimOptions options = quickOptions();
  options.duration_s = 0.25;
  options.downward_enabled = false;
  SimulatedTrial trial(test::bundledScenario("cistern"), options);
  int n = 0;
  while (auto e = trial.next()) {
    EXPECT_LE(headerOf(e->event).capture, Stamp::fromSeconds(0.25));
    ++n;
  }
  EXPECT_TRUE(trial.finished());
  EXPECT_FALSE(trial.next().has_value());
  EXPECT_GT(n, 30);
}

TEST(SimulatedTrial, RealOptionsDropFramesJitterTheCamerasAndDelayTheCompass) {
  SimOptions options = quickOptions(5);
  options.forward_enabled = false;
  options.frame_drop_probability = 0.2;
  options.timing_jitter_s = 0.004;
  options.compass = CompassOptions::clean();
  options.compass.noise_sigma_rad = 0.0;
  options.compass.latency_s = 0.2;
  SimulatedTrial trial(test::bundledScenario("paper-room"), options);
  // The first corner's turn comes at about 40 s.
  std::vector<TrialEvent> events = trial.runUntil(Stamp::fromSeconds(60.0));
  std::uint64_t frames = 0;
  std::uint64_t last_sequence = 0;
  double largest_offset_m = 0.0;
  std::vector<std::pair<double, Pose2>> truth;
  for (const auto& e : events) {
    if (const auto* t = std::get_if<GroundTruthPose>(&e.event)) truth.emplace_back(t->header.capture.seconds(), t->world_from_body);
  }
  auto truthAt = [&truth](double t_s) {
    const auto it = std::lower_bound(truth.begin(), truth.end(), t_s,
                                     [](const auto& row, double t) { return row.first < t; });
    return it == truth.end() ? truth.back().second : it->second;
  };
  double largest_error_delayed = 0.0;
  double largest_error_now = 0.0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto& e = events[i];
    if (std::holds_alternative<DownwardFrame>(e.event)) {
      ++frames;
      last_sequence = headerOf(e.event).sequence;
      // The frame was taken near its stamp, not at it.
      const double t = headerOf(e.event).capture.seconds();
      if (std::fmod(t * 100.0, 1.0) < 1e-6 || std::fmod(t * 100.0, 1.0) > 1.0 - 1e-6) {
        largest_offset_m = std::max(largest_offset_m, (e.downward_truth->world_from_body.translation() -
                                                        truthAt(t).translation()).norm());
      }
    }
    if (const auto* h = std::get_if<HeadingMeasurement>(&e.event)) {
      // A compass without noise or deviation reads the heading of 0.2 s before its stamp
      // (to the jitter's and the truth's 10 ms resolution), not the heading at the stamp.
      const double t = h->header.capture.seconds();
      if (t > 1.0) {
        largest_error_delayed =
            std::max(largest_error_delayed, std::abs(wrapAngle(h->heading_rad - truthAt(t - 0.2).theta())));
        largest_error_now = std::max(largest_error_now, std::abs(wrapAngle(h->heading_rad - truthAt(t).theta())));
      }
    }
  }
  const double dropped = static_cast<double>(last_sequence + 1 - frames) / static_cast<double>(last_sequence + 1);
  EXPECT_NEAR(dropped, 0.2, 0.04) << "a fifth of the frames lost, their numbers skipped";
  EXPECT_GT(largest_offset_m, 1e-5) << "frames are not taken exactly at their stamps";
  EXPECT_LT(largest_offset_m, 0.012 * 0.1 + 1e-4) << "but within 3 sigma of jitter at cruise speed";
  EXPECT_LT(largest_error_delayed, 0.015);
  EXPECT_GT(largest_error_now, 0.05) << "while turning";
}

TEST(SimulatedTrial, DownwardTruthCarriesTheTrueScaleAtTheVehiclesAltitude) {
  SimOptions options = quickOptions(6);
  options.forward_enabled = false;
  options.disturbance = VehicleDisturbanceOptions{};
  SimulatedTrial trial(test::bundledScenario("paper-room"), options);
  double low = 1.0;
  double high = 0.0;
  while (auto e = trial.next()) {
    if (trial.now() > Stamp::fromSeconds(20.0)) break;
    if (e->downward_truth) {
      low = std::min(low, e->downward_truth->m_per_px);
      high = std::max(high, e->downward_truth->m_per_px);
    }
  }
  const double nominal = options.downward.metresPerPixel();
  EXPECT_GT(high - low, 0.005 * nominal) << "the scale varies along the trial";
  EXPECT_LT(high - low, 0.25 * nominal);
}

TEST(SimulatedTrial, CleanOptionsLeaveEveryEffectOff) {
  SimOptions real;
  SimOptions clean = SimOptions::clean();
  EXPECT_GT(real.timing_jitter_s, 0.0);
  EXPECT_GT(real.frame_drop_probability, 0.0);
  EXPECT_GT(real.disturbance.altitude_drift_sigma_m, 0.0);
  EXPECT_TRUE(real.downward.motion_blur);
  EXPECT_EQ(clean.timing_jitter_s, 0.0);
  EXPECT_EQ(clean.frame_drop_probability, 0.0);
  EXPECT_EQ(clean.disturbance.altitude_drift_sigma_m, 0.0);
  EXPECT_EQ(clean.disturbance.pitch_sigma_rad, 0.0);
  EXPECT_EQ(clean.vehicle.sway_from_surge, 0.0);
  EXPECT_EQ(clean.compass.hard_iron_rad, 0.0);
  EXPECT_FALSE(clean.downward.motion_blur);
  EXPECT_EQ(clean.floor.pattern, FloorPattern::kConcrete);
  EXPECT_EQ(clean.forward.laser.upper_pitch_rad, 0.0);
  // What earlier versions had stays as it was.
  EXPECT_EQ(clean.compass.noise_sigma_rad, real.compass.noise_sigma_rad);
  EXPECT_EQ(clean.downward.noise_sigma_dn, real.downward.noise_sigma_dn);
  EXPECT_EQ(clean.forward.attenuation_per_m, real.forward.attenuation_per_m);
}

}  // namespace
}  // namespace tankside::core
