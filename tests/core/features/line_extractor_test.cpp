#include "tankside/core/features/line_extractor.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "synthetic_scan.h"

namespace tankside::core {
namespace {

using testing::castScan;
using testing::denseLayout;
using testing::rangefinderLayout;
using testing::Wall;

TEST(LineExtractor, SingleWallIsOneLine) {
  // A wall 1.8 m ahead, seen across the whole rangefinder view.
  std::mt19937_64 rng(1);
  const RangeScan scan =
      castScan({{{1.8, -3.0}, {1.8, 3.0}}}, Pose2(), rangefinderLayout(), 0.01, 0.0, rng);
  const LineExtraction result = LineExtractor(LineExtractorOptions::rangefinder()).extract(scan);
  ASSERT_EQ(result.lines.size(), 1u);
  const ExtractedLine& line = result.lines[0];
  EXPECT_EQ(line.inliers(), 23);
  EXPECT_EQ(result.unassigned_points, 0u);
  EXPECT_NEAR(line.fit.alpha_rad, 0.0, 0.02);
  EXPECT_NEAR(line.fit.r_m, 1.8, 0.01);
  // End points: the extreme readings at +-25 degrees, projected onto the line.
  const double half_width = 1.8 * std::tan(degreesToRadians(25.0));
  EXPECT_NEAR(std::min(line.start_m.y(), line.end_m.y()), -half_width, 0.03);
  EXPECT_NEAR(std::max(line.start_m.y(), line.end_m.y()), half_width, 0.03);
  EXPECT_GT(line.covariance_alpha_r(0, 0), 0.0);
  EXPECT_GT(line.covariance_alpha_r(1, 1), 0.0);
  const LineFeature feature = line.toFeature();
  EXPECT_EQ(feature.inliers, 23);
}

TEST(LineExtractor, DoorwayGapSplitsTheWall) {
  // A wall 2 m ahead with a 0.9 m doorway in it, seen by a dense scanner.
  std::mt19937_64 rng(2);
  const std::vector<Wall> walls = {{{2.0, -3.0}, {2.0, -0.45}}, {{2.0, 0.45}, {2.0, 3.0}}};
  const RangeScan scan = castScan(walls, Pose2(), denseLayout(), 0.01, 0.0, rng);
  const LineExtraction result = LineExtractor(LineExtractorOptions::dense()).extract(scan);
  ASSERT_EQ(result.lines.size(), 2u);
  for (const ExtractedLine& line : result.lines) {
    EXPECT_NEAR(line.fit.r_m, 2.0, 0.01);
    EXPECT_NEAR(line.fit.alpha_rad, 0.0, 0.01);
    // Each piece ends at its side of the doorway.
    const double inner = std::min(std::abs(line.start_m.y()), std::abs(line.end_m.y()));
    EXPECT_NEAR(inner, 0.45, 0.06);
  }
  // Ordered right to left: the right-hand piece (y < 0) first.
  EXPECT_LT(result.lines[0].start_m.y() + result.lines[0].end_m.y(), 0.0);
}

TEST(LineExtractor, AFarWallIsFoundByABeamWindowNotByAFixedRadius) {
  // A wall 8 m ahead: 1 degree beams hit it 0.14 m apart, so a 0.5 m radius holds only seven
  // of them, fewer than the dense profile's min_inliers, while four beams either side hold
  // nine whatever the range.
  std::mt19937_64 rng(5);
  const RangeScan scan = castScan({{{8.0, -2.0}, {8.0, 2.0}}}, Pose2(), denseLayout(), 0.01, 0.0, rng);
  LineExtractorOptions radius = LineExtractorOptions::dense();
  radius.neighbourhood_readings = 0;
  EXPECT_TRUE(LineExtractor(radius).extract(scan).lines.empty());
  const LineExtraction window = LineExtractor(LineExtractorOptions::dense()).extract(scan);
  ASSERT_EQ(LineExtractorOptions::dense().neighbourhood_readings, 4);
  ASSERT_EQ(window.lines.size(), 1u);
  EXPECT_NEAR(window.lines[0].fit.r_m, 8.0, 0.02);
  EXPECT_GE(window.lines[0].inliers(), 27);  // 2 * atan(2 / 8) spans 28 beams
}

TEST(LineExtractor, NoiseAloneGivesNoLine) {
  // Returns scattered at random over 0.5-4 m: no wall anywhere.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> range(0.5, 4.0);
  int lines_rangefinder = 0;
  int lines_dense = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    for (int dense = 0; dense < 2; ++dense) {
      const testing::BeamLayout layout = dense ? denseLayout() : rangefinderLayout();
      RangeScan scan;
      scan.max_range_m = layout.max_range_m;
      for (int i = 0; i < layout.beams; ++i) {
        RangeReading r;
        r.bearing_rad = layout.angle_min_rad + i * layout.increment_rad;
        r.range_m = range(rng);
        r.valid = true;
        scan.readings.push_back(r);
      }
      const auto options = dense ? LineExtractorOptions::dense() : LineExtractorOptions::rangefinder();
      const LineExtraction result = LineExtractor(options).extract(scan);
      (dense ? lines_dense : lines_rangefinder) += static_cast<int>(result.lines.size());
      EXPECT_GT(result.draws, 0);
    }
  }
  // Four neighbouring rangefinder readings within 8 cm of a line are a small wall as far as
  // any test can tell, so noise may rarely make one there; never on a dense scan.
  EXPECT_LE(lines_rangefinder, trials / 20);
  EXPECT_EQ(lines_dense, 0);
}

TEST(LineExtractor, TooFewPointsIsAnOutcomeNotAnError) {
  RangeScan scan;
  scan.max_range_m = 5.0;
  scan.readings = {{0.0, 1.0, 0.0, true}, {0.1, 1.0, 0.0, true}, {0.2, 0.0, 0.0, false}};
  const LineExtraction result = LineExtractor(LineExtractorOptions::rangefinder()).extract(scan);
  EXPECT_TRUE(result.lines.empty());
  EXPECT_EQ(result.stop, LineSearchStop::kTooFewPoints);
  EXPECT_EQ(result.valid_points, 2u);
  EXPECT_EQ(result.unassigned_points, 2u);
  EXPECT_STREQ(lineSearchStopName(result.stop), "too_few_points");
}

TEST(LineExtractor, SameSeedSameLines) {
  std::mt19937_64 rng(4);
  const RangeScan scan = castScan(testing::rectangularRoom(3.0, 3.5), Pose2(1.0, 1.2, 0.4),
                                  denseLayout(), 0.02, 0.001, rng);
  LineExtractorOptions options = LineExtractorOptions::dense();
  options.random_seed = 99;
  const LineExtraction a = LineExtractor(options).extract(scan);
  const LineExtraction b = LineExtractor(options).extract(scan);
  ASSERT_GE(a.lines.size(), 2u);
  ASSERT_EQ(a.lines.size(), b.lines.size());
  EXPECT_EQ(a.draws, b.draws);
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    EXPECT_EQ(a.lines[i].reading_indices, b.lines[i].reading_indices);
    EXPECT_EQ(a.lines[i].fit.alpha_rad, b.lines[i].fit.alpha_rad);
    EXPECT_EQ(a.lines[i].fit.r_m, b.lines[i].fit.r_m);
  }
}

TEST(LineExtractor, CornerPointsGoToTheWallTheyLieOn) {
  // An L corner at (2, 0.3): every reading must end on the wall it was cast from, even the
  // ones within the inlier band of both walls.
  std::mt19937_64 rng(5);
  const std::vector<Wall> walls = {{{2.0, -2.0}, {2.0, 0.3}}, {{2.0, 0.3}, {-1.0, 0.3}}};
  const RangeScan scan = castScan(walls, Pose2(), denseLayout(), 0.005, 0.0, rng);
  const LineExtraction result = LineExtractor(LineExtractorOptions::dense()).extract(scan);
  ASSERT_EQ(result.lines.size(), 2u);
  for (const ExtractedLine& line : result.lines) {
    const bool on_x_wall = std::abs(line.fit.alpha_rad) < 0.1;
    for (std::size_t i : line.reading_indices) {
      const Eigen::Vector2d p = scan.pointOf(i);
      const double off = on_x_wall ? std::abs(p.x() - 2.0) : std::abs(p.y() - 0.3);
      EXPECT_LT(off, 0.03) << "reading " << i;
    }
  }
}

void expectRefused(LineExtractorOptions options, const std::string& field) {
  try {
    LineExtractor extractor(options);
    ADD_FAILURE() << field << " was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(LineExtractor, RefusesBadOptions) {
  LineExtractorOptions o;
  o.neighbourhood_m = 0.0;
  expectRefused(o, "neighbourhood_m");
  o = {};
  o.inlier_distance_m = -0.1;
  expectRefused(o, "inlier_distance_m");
  o = {};
  o.inlier_distance_m = 0.5;  // above the neighbourhood
  expectRefused(o, "inlier_distance_m");
  o = {};
  o.min_inliers = 2;
  expectRefused(o, "min_inliers");
  o = {};
  o.min_neighbourhood_inlier_fraction = 1.5;
  expectRefused(o, "min_neighbourhood_inlier_fraction");
  o = {};
  o.max_gap_m = std::nan("");
  expectRefused(o, "max_gap_m");
  o = LineExtractorOptions::rangefinder();
  o.neighbourhood_readings = -1;
  expectRefused(o, "neighbourhood_readings");
  o = {};
  o.max_failed_draws = 0;
  expectRefused(o, "max_failed_draws");
  o = {};
  o.default_range_sigma_m = 0.0;
  expectRefused(o, "default_range_sigma_m");
  o = {};
  o.bearing_sigma_rad = -1.0;
  expectRefused(o, "bearing_sigma_rad");
  EXPECT_NO_THROW(LineExtractor(LineExtractorOptions::dense()));
}

}  // namespace
}  // namespace tankside::core
