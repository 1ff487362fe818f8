// tankside-cli slam on small logs written by the test.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../../support/cli_run.h"
#include "../features/synthetic_scan.h"
#include "cli_app.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/review/log_comparison.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;
using core::Pose2;

// This test's own directory below the build tree (tests run in parallel processes), emptied
// when the test first asks for it.
fs::path testDirectory() {
  static std::string test;
  static fs::path directory;
  const std::string current = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  if (current != test) {
    test = current;
    directory = freshDirectory("slam_cli_" + current);
  }
  return directory;
}

struct SlamRun {
  int code;
  nlohmann::json json;
  std::string err;
};

SlamRun slam(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  std::vector<std::string> full = {"slam"};
  full.insert(full.end(), args.begin(), args.end());
  const int code = runCli(full, out, err);
  SlamRun r{code, nullptr, err.str()};
  if (code == 0 && out.str().rfind('{', 0) == 0) r.json = nlohmann::json::parse(out.str());
  return r;
}

// A robot driving a circle among 8 landmarks, with odom_vw, sightings with ids, and truth.
fs::path writeCircleLog(bool with_truth, bool with_landmarks, unsigned seed) {
  const fs::path path = testDirectory() /
                        ("tankside_circle_" + std::to_string(with_truth) + std::to_string(with_landmarks) + "_" +
                         std::to_string(seed) + ".rblog");
  std::ofstream out(path);
  out.precision(10);
  out << "# rblog 1\n";
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector2d> landmarks;
  for (int j = 0; j < 8; ++j) landmarks.emplace_back(4.0 * std::cos(j * 0.785), 4.0 * std::sin(j * 0.785));
  Pose2 truth(2.0, 0.0, core::kPi / 2);
  const double v = 0.3;
  const double w = 0.15;
  const double dt = 0.1;
  for (int k = 0; k <= 1200; ++k) {
    const double t = k * dt;
    if (with_truth) out << t << " truth " << truth.x() << " " << truth.y() << " " << truth.theta() << "\n";
    // Commanded velocities with a biased gain, as real odometry is.
    out << t << " odom_vw " << v * 1.03 + 0.01 * n(rng) << " " << w * 0.98 + 0.005 * n(rng) << "\n";
    if (with_landmarks && k % 5 == 0) {
      for (int j = 0; j < 8; ++j) {
        const Eigen::Vector2d z = core::predictRangeBearing(truth, landmarks[static_cast<std::size_t>(j)]);
        if (z.x() < 5.0 && std::abs(z.y()) < 0.8) {
          out << t << " landmark " << z.x() + 0.05 * n(rng) << " " << z.y() + 0.01 * n(rng) << " " << j << "\n";
        }
      }
    }
    truth = truth * Pose2(v * dt, 0.0, w * dt);
  }
  return path;
}

TEST(SlamCommand, EkfBeatsDeadReckoningOnACircle) {
  const fs::path log = writeCircleLog(true, true, 1);
  const SlamRun ekf = slam({log.string(), "--filter", "ekf", "--known-ids", "--init-from-truth"});
  const SlamRun dr = slam({log.string(), "--filter", "deadreckon", "--init-from-truth"});
  ASSERT_EQ(ekf.code, 0) << ekf.err;
  ASSERT_EQ(dr.code, 0) << dr.err;
  EXPECT_EQ(ekf.json["filter"], "ekf");
  EXPECT_EQ(ekf.json["landmarks"], 8);
  EXPECT_GT(ekf.json["steps"].get<int>(), 1000);
  const double ekf_ate = ekf.json["ate_rmse_m"];
  const double dr_ate = dr.json["ate_rmse_m"];
  EXPECT_LT(ekf_ate, 0.15);
  EXPECT_LT(ekf_ate * 3.0, dr_ate) << "ekf " << ekf_ate << " vs dead reckoning " << dr_ate;
  EXPECT_TRUE(ekf.json["nees_mean"].is_number());
  fs::remove(log);
}

TEST(SlamCommand, WritesTrajectoryAndMapCsv) {
  const fs::path log = writeCircleLog(true, true, 2);
  const fs::path trajectory = testDirectory() / "tankside_slam_cli_traj.csv";
  const fs::path map = testDirectory() / "tankside_slam_cli_map.csv";
  const SlamRun r = slam({log.string(), "--filter", "ekf", "--known-ids", "--init-from-truth", "--trajectory",
                      trajectory.string(), "--map", map.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream t(trajectory);
  std::string header;
  std::getline(t, header);
  EXPECT_EQ(header, "t,x,y,theta");
  int rows = 0;
  for (std::string line; std::getline(t, line);) ++rows;
  EXPECT_EQ(rows, r.json["steps"].get<int>());
  std::ifstream m(map);
  std::getline(m, header);
  EXPECT_EQ(header, "id,x,y,sxx,sxy,syy");
  std::string first;
  std::getline(m, first);
  EXPECT_FALSE(first.empty());
  fs::remove(log);
  fs::remove(trajectory);
  fs::remove(map);
}

TEST(SlamCommand, WithoutTruthTheMetricsAreNull) {
  const fs::path log = writeCircleLog(false, true, 3);
  const SlamRun r = slam({log.string(), "--filter", "ekf"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.json["ate_rmse_m"].is_null());
  EXPECT_TRUE(r.json["nees_mean"].is_null());
  EXPECT_NE(r.err.find("no truth"), std::string::npos);
  fs::remove(log);
}

TEST(SlamCommand, WithoutObservationsItStillRuns) {
  const fs::path log = writeCircleLog(true, false, 4);
  const SlamRun r = slam({log.string(), "--filter", "ekf", "--init-from-truth"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json["landmarks"], 0);
  EXPECT_TRUE(r.json["ate_rmse_m"].is_number());
  EXPECT_NE(r.err.find("no landmark sightings"), std::string::npos);
  fs::remove(log);
}

TEST(SlamCommand, MalformedLogStopsWithFileAndLine) {
  const fs::path log = testDirectory() / "tankside_slam_cli_bad.rblog";
  std::ofstream(log) << "# rblog 1\n0 odom_vw 0.1 0\n1 landmark 2.0\n";
  const SlamRun r = slam({log.string(), "--filter", "ekf"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(log.string() + ":3: landmark: expected 2 or 3 fields, got 1"), std::string::npos) << r.err;
  fs::remove(log);
}

// A robot driving laps of an office with a 180-beam scanner, its odometry turning 2 degrees
// too far per metre.
fs::path writeDenseScanLog() {
  const fs::path path = testDirectory() / "dense.rblog";
  std::ofstream out(path);
  out.precision(10);
  out << "# rblog 1\n";
  const std::vector<core::testing::Wall> walls = {{{0, 0}, {8, 0}}, {{8, 0}, {8, 5}}, {{8, 5}, {0, 5}},
                                                  {{0, 5}, {0, 0}}, {{3, 2}, {5, 2}}, {{5, 2}, {5, 3}},
                                                  {{5, 3}, {3, 3}}, {{3, 3}, {3, 2}}};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const core::testing::BeamLayout layout = core::testing::denseLayout();
  Pose2 truth(1.0, 1.0, 0.0);
  double t = 0.0;
  const auto step = [&](const Pose2& delta) {
    truth = truth * delta;
    t += 0.5;
    out << t << " odom_delta " << delta.x() + 0.005 * n(rng) << " " << delta.y() << " "
        << delta.theta() + 0.035 * delta.x() + 0.003 * n(rng) << "\n";
    const core::RangeScan scan = core::testing::castScan(walls, truth, layout, 0.01, 0.0, rng, false);
    out << t << " scan " << layout.angle_min_rad << " " << layout.increment_rad << " " << layout.max_range_m;
    for (const core::RangeReading& r : scan.readings) out << " " << (r.valid ? r.range_m : 0.0);
    out << "\n" << t << " truth " << truth.x() << " " << truth.y() << " " << truth.theta() << "\n";
  };
  out << t << " truth " << truth.x() << " " << truth.y() << " " << truth.theta() << "\n";
  for (int lap = 0; lap < 2; ++lap) {
    for (int side = 0; side < 4; ++side) {
      for (int k = 0; k < (side % 2 == 0 ? 12 : 6); ++k) step(Pose2(0.5, 0.0, 0.0));
      for (int k = 0; k < 3; ++k) step(Pose2(0.0, 0.0, core::kPi / 6));
    }
  }
  return path;
}

TEST(SlamCommand, DenseScansAreMatchedForTheMotionBetweenThem) {
  const fs::path log = writeDenseScanLog();
  const SlamRun matched = slam({log.string(), "--filter", "deadreckon", "--init-from-truth"});
  const SlamRun odometry =
      slam({log.string(), "--filter", "deadreckon", "--init-from-truth", "--set", "slam.scan_matching=false"});
  ASSERT_EQ(matched.code, 0) << matched.err;
  ASSERT_EQ(odometry.code, 0) << odometry.err;
  // 96 scans, 95 matches, and none refused in a room whose walls are all in view.
  EXPECT_EQ(matched.json["scan_matching"]["matched"], 95);
  EXPECT_EQ(matched.json["scan_matching"]["refused"], 0);
  EXPECT_FALSE(odometry.json.contains("scan_matching"));
  const double matched_max = matched.json["max_error_m"];
  const double odometry_max = odometry.json["max_error_m"];
  // The odometry's bias leaks through its prior a little (the walls outweigh it about 20 to
  // 1 in heading), so the matched track drifts too, but ten times less.
  EXPECT_LT(matched_max, 0.3);
  EXPECT_LT(matched_max * 10.0, odometry_max) << "matched " << matched_max << " m vs odometry " << odometry_max << " m";
  // The corners of the room and the pillar take the drift out.
  const SlamRun ekf = slam({log.string(), "--filter", "ekf", "--init-from-truth"});
  ASSERT_EQ(ekf.code, 0) << ekf.err;
  EXPECT_LT(ekf.json["max_error_m"].get<double>(), 0.2);
  EXPECT_LT(ekf.json["ate_rmse_m"].get<double>() * 2.0, matched.json["ate_rmse_m"].get<double>());
  EXPECT_GE(ekf.json["landmarks"].get<int>(), 6);
}

TEST(SlamCommand, UsageErrors) {
  EXPECT_EQ(slam({}).code, 2);
  EXPECT_EQ(slam({"x.rblog"}).code, 2) << "--filter is required";
  EXPECT_EQ(slam({"x.rblog", "--filter", "ekf", "--seed", "minus"}).code, 2);
  EXPECT_EQ(slam({"x.rblog", "--filter", "ukf"}).code, 1);
  EXPECT_EQ(slam({"/nonexistent.rblog", "--filter", "ekf"}).code, 1);
  EXPECT_EQ(slam({"--help"}).code, 0);
}

// Bounded work per step. Landmarks crowded within 30 cm and seen together make every
// sighting compatible with every landmark: the joint search has n! hypotheses (before its node
// budget, 10 such landmarks took over a minute per filter). The log is written by the test.
fs::path writeCrowdedLog(int landmarks, int sets) {
  const fs::path path = testDirectory() / ("crowded_" + std::to_string(landmarks) + ".rblog");
  std::ofstream out(path);
  out.precision(10);
  out << "# rblog 1\n";
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector2d> cluster;
  for (int j = 0; j < landmarks; ++j) cluster.emplace_back(2.0 + 0.1 * (j % 3), 0.1 * (j / 3) - 0.15);
  const Pose2 truth(0.0, 0.0, 0.0);
  for (int k = 0; k < sets; ++k) {
    const double t = 0.2 * k;
    out << t << " truth 0 0 0\n";
    out << t << " odom_vw 0 0\n";
    for (const Eigen::Vector2d& p : cluster) {
      const Eigen::Vector2d z = core::predictRangeBearing(truth, p);
      out << t << " landmark " << z.x() + 0.02 * n(rng) << " " << z.y() + 0.005 * n(rng) << "\n";
    }
  }
  return path;
}

TEST(SlamCommand, CrowdedLandmarksSeenTogetherStopAtTheSearchBudget) {
  const fs::path log = writeCrowdedLog(10, 8);
  for (const std::string filter : {"ekf", "fastslam"}) {
    const SlamRun r = slam({log.string(), "--filter", filter, "--init-from-truth"});
    ASSERT_EQ(r.code, 0) << filter << ": " << r.err;
    const auto& limits = r.json["limits"];
    // The first set makes the landmarks; from the second on every set is ambiguous ...
    EXPECT_EQ(limits["association_budget_exhausted_steps"].get<int>(), 7) << filter;
    EXPECT_EQ(limits["observations_beyond_limit"].get<int>(), 0);
    // ... and nothing was guessed: only the first set's sightings were used (as new landmarks).
    EXPECT_EQ(r.json["observations_used"].get<int>(), 10) << filter;
    EXPECT_EQ(r.json["observations_rejected"].get<int>(), 70) << filter;
    EXPECT_EQ(r.json["landmarks"].get<int>(), 10) << filter;
  }
}

TEST(SlamCommand, ThousandsOfSightingsAtOneTimeAreCutToTheNearest) {
  const fs::path path = testDirectory() / "flood.rblog";
  {
    std::ofstream out(path);
    out.precision(10);
    out << "# rblog 1\n";
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> range(0.5, 30.0);
    std::uniform_real_distribution<double> bearing(-3.0, 3.0);
    for (int k = 0; k < 3; ++k) {
      const double t = 0.5 * k;
      out << t << " truth 0 0 0\n" << t << " odom_vw 0 0\n";
      for (int i = 0; i < 3000; ++i) out << t << " landmark " << range(rng) << " " << bearing(rng) << "\n";
    }
  }
  for (const std::string filter : {"ekf", "fastslam"}) {
    const SlamRun r = slam({path.string(), "--filter", filter, "--init-from-truth"});
    ASSERT_EQ(r.code, 0) << filter << ": " << r.err;
    EXPECT_EQ(r.json["limits"]["observations_beyond_limit"].get<int>(), 3 * (3000 - 64)) << filter;
    EXPECT_LE(r.json["landmarks"].get<int>(), 3 * 64) << filter;
  }
  // The map's own bound: at most max_landmarks, the rest refused and counted.
  const SlamRun capped = slam({path.string(), "--filter", "ekf", "--set", "ekf.max_landmarks=50"});
  ASSERT_EQ(capped.code, 0) << capped.err;
  EXPECT_EQ(capped.json["landmarks"].get<int>(), 50);
  EXPECT_GT(capped.json["limits"]["landmarks_refused_at_limit"].get<int>(), 0);
}

TEST(SlamCommand, TheConsistencyCheckIsReported) {
  // The log's sightings have range noise 0.05 m and bearing noise 0.01 rad.
  const fs::path log = writeCircleLog(true, true, 5);
  const auto run = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {log.string(), "--filter", "ekf", "--init-from-truth"};
    args.insert(args.end(), extra.begin(), extra.end());
    const SlamRun r = slam(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.json["consistency"];
  };
  // The defaults believe the sightings noisier than they are (0.1 m + 2 %, 1.5 degrees): the
  // innovations are smaller than the filter expects.
  const auto defaults = run({});
  EXPECT_GT(defaults["windows"].get<int>(), 10);
  EXPECT_EQ(defaults["state"].get<std::string>(), "pessimistic");
  EXPECT_EQ(defaults["overconfident_windows"].get<int>(), 0);
  // Told the truth about the noise, the filter is consistent.
  const auto told = run({"--set", "slam.range_sigma_m=0.05", "--set", "slam.range_sigma_per_m=0", "--set",
                         "slam.bearing_sigma_rad=0.01"});
  EXPECT_EQ(told["state"].get<std::string>(), "consistent");
  EXPECT_EQ(told["recoveries"].get<int>(), 0);
  // Believing the sightings 2.5 times better than they are, it is overconfident, says so and
  // widens its pose uncertainty. (Far more overconfident, its gates refuse the sightings
  // instead: that shows in observations_rejected, not here.)
  const auto overconfident = run({"--set", "slam.range_sigma_m=0.02", "--set", "slam.range_sigma_per_m=0",
                                  "--set", "slam.bearing_sigma_rad=0.004"});
  EXPECT_GT(overconfident["overconfident_windows"].get<int>(), 0);
  EXPECT_GT(overconfident["recoveries"].get<int>(), 0);
  const SlamRun dr = slam({log.string(), "--filter", "deadreckon"});
  ASSERT_EQ(dr.code, 0) << dr.err;
  EXPECT_FALSE(dr.json.contains("consistency"));
}

TEST(CompareCommand, BothRunsAreTheSlamCommandsOwn) {
  const fs::path log = writeCircleLog(true, true, 7);
  const fs::path preset = testDirectory() / "b.yaml";
  std::ofstream(preset) << "fastslam:\n  particles: 60\n";
  std::ostringstream out;
  std::ostringstream err;
  const int code = runCli({"compare", log.string(), "--known-ids", "--init-from-truth", "--seed", "3", "--filter", "ekf",
                           "--filter-b", "fastslam", "--params-b", preset.string()},
                          out, err);
  ASSERT_EQ(code, 0) << err.str();
  const nlohmann::json both = nlohmann::json::parse(out.str());
  const SlamRun a = slam({log.string(), "--filter", "ekf", "--known-ids", "--init-from-truth", "--seed", "3"});
  const SlamRun b = slam({log.string(), "--filter", "fastslam", "--known-ids", "--init-from-truth", "--seed", "3",
                          "--params", preset.string()});
  ASSERT_EQ(a.code, 0);
  ASSERT_EQ(b.code, 0);
  EXPECT_EQ(both["a"]["result"]["filter"], "ekf");
  EXPECT_EQ(both["b"]["result"]["filter"], "fastslam");
  EXPECT_EQ(both["b"]["changed"]["fastslam.particles"], "60");
  for (const char* metric : {"ate_rmse_m", "max_error_m", "final_error_m", "nees_mean", "steps", "landmarks"}) {
    EXPECT_EQ(both["a"]["result"][metric], a.json[metric]) << metric;
    EXPECT_EQ(both["b"]["result"][metric], b.json[metric]) << metric;
  }
  EXPECT_DOUBLE_EQ(both["difference"]["ate_rmse_m"].get<double>(),
                   b.json["ate_rmse_m"].get<double>() - a.json["ate_rmse_m"].get<double>());

  std::ostringstream table;
  std::ostringstream table_err;
  ASSERT_EQ(runCli({"compare", log.string(), "--known-ids", "--init-from-truth", "--filter", "ekf", "--filter-b",
                    "deadreckon", "--table"},
                   table, table_err),
            0)
      << table_err.str();
  const std::string text = table.str();
  EXPECT_EQ(text.rfind("| metric | A (ekf) | B (deadreckon) | B - A |\n|---|---|---|---|\n", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 10) << text;
  EXPECT_NE(text.find("| ATE RMSE (m) |"), std::string::npos) << text;
}

TEST(CompareCommand, ABadSetIsRefusedNamingItsOption) {
  const fs::path log = writeCircleLog(true, true, 8);
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(runCli({"compare", log.string(), "--set-b", "fastslam.particles=0"}, out, err), 1);
  EXPECT_NE(err.str().find("--set-b fastslam.particles"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty());
}

// The station's Compare dock runs each set with core::LogComparisonRun: its figures must be
// those `compare --init-from-truth` prints for the same two sets.
TEST(CompareCommand, TheStationsComparisonRunHoldsCompareFigures) {
  const fs::path log = writeCircleLog(true, true, 9);
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(runCli({"compare", log.string(), "--known-ids", "--init-from-truth", "--seed", "3", "--filter", "ekf",
                    "--filter-b", "fastslam", "--set-b", "fastslam.particles=60"},
                   out, err),
            0)
      << err.str();
  const nlohmann::json both = nlohmann::json::parse(out.str());

  const auto request = [&](const std::string& label, const std::string& filter, bool fewer_particles) {
    core::ParameterRegistry registry;
    core::defineCoreParameters(registry);
    registry.setFromText("slam.filter", filter);
    registry.setFromText("fastslam.seed", "3");
    if (fewer_particles) registry.setFromText("fastslam.particles", "60");
    return core::ComparisonRequest{log.string(), label, registry.values(), true};
  };
  core::LogComparisonRun a(request("A", "ekf", false));
  core::LogComparisonRun b(request("B", "fastslam", true));
  while (!a.finished() || !b.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(a.result()) << a.error();
  ASSERT_TRUE(b.result()) << b.error();
  EXPECT_EQ(a.progress(), 1.0);
  EXPECT_EQ(a.result()->track.filter, "A:ekf");
  EXPECT_EQ(b.result()->track.filter, "B:fastslam");
  const std::vector<std::pair<std::string, std::string>> changed = b.result()->changed;
  EXPECT_NE(std::find(changed.begin(), changed.end(), std::pair<std::string, std::string>{"fastslam.particles", "60"}),
            changed.end());
  for (const auto& [run, json] : {std::pair{&a, both["a"]["result"]}, std::pair{&b, both["b"]["result"]}}) {
    const core::ComparisonResult r = *run->result();
    for (const char* metric : {"ate_rmse_m", "rmse_unaligned_m", "max_error_m", "final_error_m", "nees_mean", "steps",
                               "landmarks"}) {
      const std::optional<double> value = core::comparisonValue(r, metric);
      ASSERT_TRUE(value) << run->label() << " " << metric;
      EXPECT_EQ(*value, json[metric].get<double>()) << run->label() << " " << metric;
    }
    EXPECT_EQ(r.steps, r.track.rows.size());
  }
}

TEST(CompareCommand, AComparisonRunOfAMissingLogSaysWhy) {
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  core::LogComparisonRun run({(testDirectory() / "no-such.mcap").string(), "A", registry.values(), false});
  while (!run.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FALSE(run.result());
  EXPECT_NE(run.error().find("no-such.mcap"), std::string::npos) << run.error();
  EXPECT_EQ(run.error().rfind("A: ", 0), 0u) << run.error();
}

}  // namespace
}  // namespace tankside::cli
