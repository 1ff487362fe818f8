#include "tankside/core/review/review_series.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

TrajectoryRow row(double t, double x, double y, double theta, double var_xy, double var_theta) {
  TrajectoryRow r;
  r.t_s = t;
  r.world_from_body = Pose2(x, y, theta);
  r.covariance = Eigen::Vector3d(var_xy, var_xy, var_theta).asDiagonal();
  return r;
}

ReviewData straightLine() {
  ReviewData data;
  // Truth along x at 1 m/s from t = 0 to 10 s; the estimate 0.3 m left of it, 0.1 rad off.
  for (int i = 0; i <= 10; ++i) data.truth.push_back({double(i), Pose2(i, 0.0, 0.0)});
  FilterTrack ekf{"ekf", {}};
  for (int i = 0; i <= 20; ++i) ekf.rows.push_back(row(0.5 * i + 0.25, 0.5 * i + 0.25, 0.3, 0.1, 0.01, 0.0025));
  data.tracks.push_back(ekf);
  return data;
}

TEST(ReviewSeries, PoseErrorAgainstInterpolatedTruthWithTheFiltersBounds) {
  const std::vector<TruthSample> truth = {{0.0, Pose2(0, 0, 0)}, {2.0, Pose2(2, 0, 0.2)}};
  const auto error = poseError(row(1.0, 1.0, 0.3, 0.0, 0.01, 0.0025), truth);
  ASSERT_TRUE(error);
  EXPECT_NEAR(error->position_m, 0.3, 1e-12);
  EXPECT_NEAR(error->heading_rad, 0.1, 1e-12);            // truth at t = 1 s is 0.1 rad
  EXPECT_NEAR(error->position_bound_m, 2.0 * std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(error->heading_bound_rad, 0.1, 1e-12);
  ASSERT_TRUE(error->nees);
  EXPECT_NEAR(*error->nees, 0.09 / 0.01 + 0.01 / 0.0025, 1e-9);
  // Outside the truth's span there is nothing to compare with.
  EXPECT_FALSE(poseError(row(2.5, 0, 0, 0, 0.01, 0.01), truth));
  // A zero covariance gives no NEES (as the metrics' nees_mean skips such rows).
  EXPECT_FALSE(poseError(row(1.0, 1.0, 0.0, 0.0, 0.0, 0.0), truth)->nees);
}

TEST(ReviewSeries, NeesIntervalIsTheChiSquareQuantilesForThreeDof) {
  const NeesInterval i95 = neesInterval(0.95);
  EXPECT_NEAR(i95.lower, 0.215795, 1e-5);  // chi-square(3) 2.5 % and 97.5 % points
  EXPECT_NEAR(i95.upper, 9.348404, 1e-5);
  const NeesInterval i99 = neesInterval(0.99);
  EXPECT_NEAR(i99.lower, 0.071722, 1e-5);
  EXPECT_NEAR(i99.upper, 12.838156, 1e-5);
  EXPECT_THROW(neesInterval(1.0), std::invalid_argument);
}

TEST(ReviewSeries, ErrorPlotsCarryEachFilterAndItsBound) {
  const ReviewData data = straightLine();
  const Plot position = positionErrorPlot(data);
  EXPECT_TRUE(position.empty_reason.empty());
  ASSERT_EQ(position.series.size(), 2u);
  EXPECT_EQ(position.series[0].label, "ekf");
  EXPECT_FALSE(position.series[0].bound);
  EXPECT_EQ(position.series[1].label, "ekf 2-sigma");
  EXPECT_TRUE(position.series[1].bound);
  // Rows at 0.25 ... 9.75 s are inside the truth's span; 10.25 s is not.
  ASSERT_EQ(position.series[0].t_s.size(), 20u);
  EXPECT_DOUBLE_EQ(position.series[0].t_s.front(), 0.25);
  for (double e : position.series[0].value) EXPECT_NEAR(e, 0.3, 1e-9);
  for (double b : position.series[1].value) EXPECT_NEAR(b, 2.0 * std::sqrt(0.02), 1e-12);

  const Plot heading = headingErrorPlot(data);
  ASSERT_EQ(heading.series.size(), 3u);
  EXPECT_NEAR(heading.series[0].value[3], -0.1, 1e-12);  // truth 0 minus estimate 0.1
  EXPECT_NEAR(heading.series[2].value[3], -0.1, 1e-12);  // the lower bound, -2 sigma

  const Plot nees = neesPlot(data);
  ASSERT_EQ(nees.series.size(), 3u);  // ekf, lower, upper
  EXPECT_NEAR(nees.series[0].value[0], 0.09 / 0.01 + 0.01 / 0.0025, 1e-9);
  EXPECT_EQ(nees.series[1].t_s, nees.series[0].t_s);  // the interval at every row's time
  EXPECT_NEAR(nees.series[2].value[5], 9.348404, 1e-5);
}

TEST(ReviewSeries, WithoutTruthTheErrorPlotsSayWhy) {
  ReviewData data = straightLine();
  data.truth.clear();
  for (const Plot& p : {positionErrorPlot(data), headingErrorPlot(data), neesPlot(data)}) {
    EXPECT_TRUE(p.series.empty());
    EXPECT_NE(p.empty_reason.find("no ground truth"), std::string::npos) << p.key;
  }
  EXPECT_NE(laserRangePlot(data).empty_reason.find("no forward frames"), std::string::npos);
  EXPECT_NE(voScorePlot(data).empty_reason.find("no downward frames"), std::string::npos);
  EXPECT_EQ(reviewPlots(data).size(), 5u);
}

TEST(ReviewSeries, LaserRangeOneSeriesPerSegmentSkippingInvalidReadings) {
  ReviewData data;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  data.laser = {{1.0, {1.5, nan, 2.0}}, {2.0, {1.6, 1.7, nan}}};
  const Plot plot = laserRangePlot(data);
  ASSERT_EQ(plot.series.size(), 3u);
  EXPECT_EQ(plot.series[0].value, (std::vector<double>{1.5, 1.6}));
  EXPECT_EQ(plot.series[1].t_s, (std::vector<double>{2.0}));
  EXPECT_EQ(plot.series[2].value, (std::vector<double>{2.0}));

  data.vo = {{1.0, 0.9, true}, {2.0, 0.3, false}, {3.0, 0.95, true}};
  const Plot vo = voScorePlot(data);
  ASSERT_EQ(vo.series.size(), 2u);
  EXPECT_EQ(vo.series[0].value, (std::vector<double>{0.9, 0.95}));
  EXPECT_EQ(vo.series[1].t_s, (std::vector<double>{2.0}));
}

TEST(ReviewSeries, ClipKeepsTheRangeAndTheSpanCoversEverySeries) {
  const Plot position = positionErrorPlot(straightLine());
  const Plot clipped = clipPlot(position, 2.0, 4.0);
  ASSERT_EQ(clipped.series.size(), 2u);
  EXPECT_EQ(clipped.series[0].t_s, (std::vector<double>{2.25, 2.75, 3.25, 3.75}));
  EXPECT_EQ(clipped.series[1].t_s.size(), 4u);
  const auto span = plotTimeSpan(position);
  ASSERT_TRUE(span);
  EXPECT_DOUBLE_EQ(span->first, 0.25);
  EXPECT_DOUBLE_EQ(span->second, 9.75);
  EXPECT_FALSE(plotTimeSpan(Plot{}));
}

}  // namespace
}  // namespace tankside::core
