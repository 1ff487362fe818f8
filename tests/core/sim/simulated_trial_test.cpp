#include "tankside/core/sim/simulated_trial.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim_test_scenarios.h"
#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

SimOptions quickOptions(std::uint64_t seed = 1) {
  SimOptions options;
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

}  // namespace
}  // namespace tankside::core
