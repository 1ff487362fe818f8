#include "tankside/core/review/review_recorder.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

Snapshot state(double t_s, double x) {
  Snapshot s;
  s.stamp = Stamp::fromSeconds(t_s);
  s.filter = "ekf";
  s.world_from_body = Pose2(x, 0.0, 0.0);
  s.pose_covariance = Eigen::Matrix3d::Identity() * 0.01;
  s.truth = Pose2(x + 0.1, 0.0, 0.0);
  s.dead_reckoning = Pose2(x - 0.2, 0.0, 0.0);
  return s;
}

TEST(ReviewRecorder, StatesBecomeTracksTruthAndSamples) {
  ReviewRecorder recorder;
  LaserScan laser;
  laser.segments.resize(2);
  laser.segments[0].validity = SegmentValidity::kValid;
  laser.segments[0].range_m = 1.25;
  VoFrameResult vo;
  vo.has_reference = true;
  vo.header.capture = Stamp::fromSeconds(0.9);
  vo.shift.score = 0.87;
  vo.shift.valid = true;

  recorder.record(state(1.0, 0.0), &laser, &vo);
  recorder.record(state(1.0, 5.0));      // the same state again: nothing added
  recorder.record(state(2.0, 1.0), nullptr, &vo);  // the same VO match again: no sample
  recorder.record(state(3.0, 2.0));

  const ReviewData& data = recorder.data();
  ASSERT_EQ(data.tracks.size(), 2u);
  ASSERT_NE(recorder.estimateTrack(), nullptr);
  EXPECT_EQ(recorder.estimateTrack()->filter, "ekf");
  ASSERT_EQ(recorder.estimateTrack()->rows.size(), 3u);
  EXPECT_DOUBLE_EQ(recorder.estimateTrack()->rows[2].world_from_body.x(), 2.0);
  EXPECT_DOUBLE_EQ(recorder.deadReckoningTrack()->rows[1].world_from_body.x(), 0.8);
  ASSERT_EQ(data.truth.size(), 3u);
  EXPECT_DOUBLE_EQ(data.truth[1].t_s, 2.0);
  ASSERT_EQ(data.laser.size(), 1u);
  EXPECT_DOUBLE_EQ(data.laser[0].range_m[0], 1.25);
  EXPECT_TRUE(std::isnan(data.laser[0].range_m[1]));
  ASSERT_EQ(data.vo.size(), 1u);
  EXPECT_DOUBLE_EQ(data.vo[0].t_s, 0.9);

  // The error plot from these states: 0.1 m for the estimate, 0.3 m for dead reckoning.
  const Plot position = positionErrorPlot(data);
  ASSERT_EQ(position.series.size(), 4u);
  EXPECT_NEAR(position.series[0].value[1], 0.1, 1e-12);
  EXPECT_NEAR(position.series[2].value[1], 0.3, 1e-12);

  recorder.clear();
  EXPECT_TRUE(recorder.data().tracks.empty());
  EXPECT_EQ(recorder.estimateTrack(), nullptr);
}

StationStatePtr published(double t_s, double x, std::shared_ptr<const LaserScan> laser, double laser_t_s) {
  auto s = std::make_shared<StationState>();
  s->stamp = Stamp::fromSeconds(t_s);
  s->snapshot = std::make_shared<const Snapshot>(state(t_s, x));
  s->laser = std::move(laser);
  s->laser_stamp = Stamp::fromSeconds(laser_t_s);
  return s;
}

TEST(ReviewRecorder, TheWholeHistoryOneRowPerStateAndAnEarlierPassBeyondIt) {
  auto laser = std::make_shared<LaserScan>();
  laser->segments.resize(3);
  auto later_laser = std::make_shared<LaserScan>(*laser);
  StateHistory history;
  for (int i = 0; i < 50; ++i) {
    // A new forward frame every fifth state; the states between carry the same result.
    const int frame = i / 5;
    history.add(published(0.1 * i, 0.01 * i, frame % 2 == 0 ? laser : later_laser, 0.5 * frame));
  }
  ReviewRecorder recorder;
  recorder.recordHistory(history);
  EXPECT_EQ(recorder.statesRecorded(), history.size());
  EXPECT_EQ(recorder.data().truth.size(), 50u);
  EXPECT_EQ(recorder.data().laser.size(), 10u);  // one sample per forward frame, not per state
  EXPECT_EQ(recorder.deadReckoningTrack()->rows.size(), 50u);
  const ReviewData whole = recorder.data();

  // Sought back to 2 s: the history ends there, the earlier pass supplies the rest.
  history.truncateFrom(Stamp::fromSeconds(2.05));
  recorder.recordHistory(history);
  EXPECT_EQ(recorder.statesRecorded(), 21u);
  recorder.extendWith(whole);
  EXPECT_EQ(recorder.statesRecorded(), 50u);
  EXPECT_EQ(recorder.data().truth.size(), 50u);
  EXPECT_EQ(recorder.data().laser.size(), 10u);
  EXPECT_DOUBLE_EQ(recorder.estimateTrack()->rows.back().world_from_body.x(), 0.49);
  EXPECT_DOUBLE_EQ(recorder.estimateTrack()->rows[21].t_s, 2.1);

  // Sought back to the very start: the history holds nothing yet, the earlier pass all.
  history.clear();
  recorder.recordHistory(history);
  EXPECT_EQ(recorder.statesRecorded(), 0u);
  recorder.extendWith(whole);
  EXPECT_EQ(recorder.statesRecorded(), 50u);
  EXPECT_EQ(recorder.data().laser.size(), 10u);
  EXPECT_EQ(recorder.data().vo.size(), whole.vo.size());
}

}  // namespace
}  // namespace tankside::core
