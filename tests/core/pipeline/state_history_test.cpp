#include "tankside/core/pipeline/state_history.h"

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

// A state at `t_s` whose estimate is at x = t_s, with a new 100 x 100 picture when `picture`.
StationStatePtr stateAt(double t_s, bool picture, std::shared_ptr<const ForwardFrame>& last_frame) {
  auto s = std::make_shared<StationState>();
  s->stamp = Stamp::fromSeconds(t_s);
  auto snapshot = std::make_shared<Snapshot>();
  snapshot->stamp = s->stamp;
  snapshot->world_from_body = Pose2(t_s, 0.0, 0.0);
  s->snapshot = snapshot;
  if (picture) {
    auto frame = std::make_shared<ForwardFrame>();
    frame->header.capture = s->stamp;
    frame->image_bgr = cv::Mat(100, 100, CV_8UC3, cv::Scalar::all(1));
    last_frame = frame;
  }
  s->forward = last_frame;
  return s;
}

TEST(StateHistory, FindsTheStateAtAnyTimeAndLetsOldPicturesGo) {
  StateHistoryOptions options;
  options.picture_window_s = 1.0;
  StateHistory history(options);
  std::shared_ptr<const ForwardFrame> frame;
  for (int i = 0; i <= 100; ++i) history.add(stateAt(i * 0.1, i % 2 == 0, frame));
  EXPECT_EQ(history.size(), 101u);
  EXPECT_EQ(history.at(Stamp::fromSeconds(5.04))->stamp, Stamp::fromSeconds(5.0));
  EXPECT_EQ(history.at(Stamp::fromSeconds(-1.0))->stamp, Stamp());  // before the first: the first
  EXPECT_EQ(history.at(Stamp::fromSeconds(99.0))->stamp, Stamp::fromSeconds(10.0));
  EXPECT_FALSE(history.at(Stamp::fromSeconds(5.0))->forward);   // older than the window: no picture
  EXPECT_TRUE(history.at(Stamp::fromSeconds(9.5))->forward);    // the newest second keeps them
  EXPECT_EQ(history.at(Stamp::fromSeconds(5.0))->snapshot->world_from_body.x(), 5.0);
  EXPECT_EQ(history.after(Stamp::fromSeconds(5.0))->stamp, Stamp::fromSeconds(5.1));  // the next step
  EXPECT_EQ(history.after(Stamp::fromSeconds(-1.0))->stamp, Stamp());
  EXPECT_FALSE(history.after(Stamp::fromSeconds(10.0)));
  // By kind: the pictures are those of the window, the states without them about 1 kB each.
  const StateHistory::Usage usage = history.usage();
  EXPECT_GT(usage.pictures, 6u * 30000u);
  EXPECT_LT(usage.pictures, 7u * 30000u);
  EXPECT_GT(usage.states, 101u * sizeof(StationState));
  EXPECT_LT(usage.states, 101u * 2000u);
  EXPECT_EQ(usage.track, 128u * sizeof(StateHistory::TrackPoint));  // 101 points, grown by doubling
  EXPECT_EQ(usage.checkpoints, 0u);
  // 6 pictures of 30 000 bytes in the window (9.0, 9.2, ... 10.0), counted once each.
  EXPECT_GT(history.bytes(), 6u * 30000u);
  EXPECT_LT(history.bytes(), 7u * 30000u + 101u * 2000u);
  const auto track = history.track(Stamp::fromSeconds(2.0));
  ASSERT_EQ(track.size(), 21u);
  EXPECT_EQ(track.back().estimate.x(), 2.0);

  history.truncateFrom(Stamp::fromSeconds(3.0));
  EXPECT_EQ(history.lastStamp(), Stamp::fromSeconds(2.9));
  EXPECT_EQ(history.track(Stamp::fromSeconds(99.0)).size(), 30u);
  // A state earlier than the newest drops what came after it.
  history.add(stateAt(1.05, true, frame));
  EXPECT_EQ(history.lastStamp(), Stamp::fromSeconds(1.05));
  EXPECT_EQ(history.size(), 12u);
}

TEST(StateHistory, StaysWithinItsBudget) {
  StateHistoryOptions options;
  options.picture_window_s = 0.5;
  options.max_bytes = 400000;  // the whole track (2000 points) takes about 150 kB of it
  StateHistory history(options);
  std::shared_ptr<const ForwardFrame> frame;
  for (int i = 0; i < 2000; ++i) history.add(stateAt(i * 0.01, true, frame));
  EXPECT_LE(history.bytes(), options.max_bytes);
  EXPECT_LT(history.size(), 2000u);
  EXPECT_EQ(history.lastStamp(), Stamp::fromSeconds(19.99));
  EXPECT_EQ(history.track(Stamp::fromSeconds(99.0)).size(), 2000u);  // the track stays whole
}

TEST(StateHistory, KeepsOneParticleCloudPerIntervalAndEveryPose) {
  StateHistoryOptions options;
  options.picture_window_s = 0.51;
  options.cloud_interval_s = 0.5;
  StateHistory history(options);
  std::shared_ptr<const ForwardFrame> frame;
  const auto withCloud = [&](double t_s) {
    auto s = std::make_shared<StationState>(*stateAt(t_s, true, frame));
    auto snapshot = std::make_shared<Snapshot>(*s->snapshot);
    snapshot->filter = "fastslam";
    snapshot->pose_covariance = Eigen::Matrix3d::Identity() * t_s;
    snapshot->particles.assign(1000, ParticleState{Pose2(t_s, 1.0, 0.0), 1e-3});
    s->snapshot = snapshot;
    return StationStatePtr(s);
  };
  for (int i = 0; i < 300; ++i) history.add(withCloud(i / 30.0));  // 10 s at 30 states a second
  std::size_t clouds = 0;
  for (int i = 0; i < 300; ++i) {
    const StationStatePtr s = history.at(Stamp::fromSeconds(i / 30.0));
    ASSERT_TRUE(s && s->snapshot);
    // Every state keeps its own pose and covariance.
    EXPECT_DOUBLE_EQ(s->snapshot->world_from_body.x(), i / 30.0);
    EXPECT_DOUBLE_EQ(s->snapshot->pose_covariance(0, 0), i / 30.0);
    EXPECT_EQ(s->cloud_thinned, s->snapshot->particles.empty());
    if (!s->snapshot->particles.empty()) ++clouds;
  }
  // Outside the picture window (the newest 0.51 s, 16 states): one cloud per 0.5 s interval.
  EXPECT_EQ(clouds, 16u + 19u);
  // A thinned state is drawn with the nearest kept cloud: the one at 4.0 s for 4.1 s, the
  // one at 4.5 s (first state of its interval) for 4.4 s.
  const SnapshotPtr near_4_1 = history.cloudAt(Stamp::fromSeconds(4.1));
  ASSERT_TRUE(near_4_1);
  EXPECT_NEAR(near_4_1->particles.front().world_from_body.x(), 4.0, 1e-9);
  const SnapshotPtr near_4_4 = history.cloudAt(Stamp::fromSeconds(4.4));
  ASSERT_TRUE(near_4_4);
  EXPECT_NEAR(near_4_4->particles.front().world_from_body.x(), 4.5, 1e-9);
  // The thinned states are counted without their clouds: about 35 clouds of 32 kB, not 300.
  EXPECT_LT(history.usage().states, 40u * 1000u * sizeof(ParticleState) + 300u * 2000u);

  // Without particles (EKF SLAM) there is no cloud to draw.
  StateHistory ekf(options);
  for (int i = 0; i < 60; ++i) ekf.add(stateAt(i / 30.0, true, frame));
  EXPECT_FALSE(ekf.cloudAt(Stamp::fromSeconds(0.5)));
  EXPECT_FALSE(ekf.at(Stamp::fromSeconds(0.1))->cloud_thinned);
}

TEST(StateHistory, KeepsCheckpointsInTimeOrder) {
  StateHistoryOptions options;
  options.max_checkpoints = 8;
  StateHistory history(options);
  for (int i = 0; i < 20; ++i) {
    StateHistory::Checkpoint c;
    c.stamp = Stamp::fromSeconds(i);
    history.addCheckpoint(c);
  }
  EXPECT_LE(history.checkpointCount(), 8u);
  EXPECT_FALSE(history.checkpointAtOrBefore(Stamp::fromSeconds(-0.5)));
  EXPECT_EQ(history.checkpointAtOrBefore(Stamp::fromSeconds(0.5))->stamp, Stamp());
  EXPECT_EQ(history.checkpointAtOrBefore(Stamp::fromSeconds(19.5))->stamp, Stamp::fromSeconds(19.0));
  history.truncateFrom(Stamp::fromSeconds(10.0));
  EXPECT_LT(history.checkpointAtOrBefore(Stamp::fromSeconds(19.5))->stamp, Stamp::fromSeconds(10.0));
}

}  // namespace
}  // namespace tankside::core
