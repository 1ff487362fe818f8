// tankside-cli slam on small logs written by the test.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_app.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;
using core::Pose2;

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
  const fs::path path = fs::temp_directory_path() /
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
  const fs::path trajectory = fs::temp_directory_path() / "tankside_slam_cli_traj.csv";
  const fs::path map = fs::temp_directory_path() / "tankside_slam_cli_map.csv";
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
  const fs::path log = fs::temp_directory_path() / "tankside_slam_cli_bad.rblog";
  std::ofstream(log) << "# rblog 1\n0 odom_vw 0.1 0\n1 landmark 2.0\n";
  const SlamRun r = slam({log.string(), "--filter", "ekf"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(log.string() + ":3: landmark: expected 2 or 3 fields, got 1"), std::string::npos) << r.err;
  fs::remove(log);
}

TEST(SlamCommand, UsageErrors) {
  EXPECT_EQ(slam({}).code, 2);
  EXPECT_EQ(slam({"x.rblog"}).code, 2) << "--filter is required";
  EXPECT_EQ(slam({"x.rblog", "--filter", "ekf", "--seed", "minus"}).code, 2);
  EXPECT_EQ(slam({"x.rblog", "--filter", "ukf"}).code, 1);
  EXPECT_EQ(slam({"/nonexistent.rblog", "--filter", "ekf"}).code, 1);
  EXPECT_EQ(slam({"--help"}).code, 0);
}

}  // namespace
}  // namespace tankside::cli
