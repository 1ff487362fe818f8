// tankside-cli sim, run in-process as outside tools would run the binary.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_app.h"
#include "tankside/core/log/logged_tank_outline.h"
#include "tankside/core/sim/scenario_loader.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out;
  std::string err;
};

Result run(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = runCli(args, out, err);
  return {code, out.str(), err.str()};
}

fs::path freshDirectory(const std::string& name) {
  const fs::path dir = fs::path(TANKSIDE_BINARY_DIR) / "test-output" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(CliSim, RunsABundledScenarioAndSummarisesIt) {
  const fs::path frames = freshDirectory("sim-frames");
  const Result r = run({"sim", "--scenario", "paper-room", "--duration", "0.5", "--seed", "7",
                        "--frames", frames.string(), "--frame-stride", "5", "--set", "sim.realism=clean", "--set",
                        "sim.floor.texel_m=0.002", "--set", "sim.downward.height_above_floor_m=0.8"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary.at("scenario"), "paper-room");
  EXPECT_EQ(summary.at("seed"), 7);
  EXPECT_DOUBLE_EQ(summary.at("duration_s").get<double>(), 0.5);
  EXPECT_EQ(summary.at("events").at("forward_frame"), 16);
  EXPECT_EQ(summary.at("events").at("downward_frame"), 16);
  EXPECT_EQ(summary.at("events").at("heading"), 11);
  EXPECT_EQ(summary.at("events").at("truth"), 51);
  EXPECT_EQ(summary.at("events").at("truth_landmark"), 4);
  EXPECT_EQ(summary.at("frames_written"), 8);
  EXPECT_GT(summary.at("elapsed_s").get<double>(), 0.0);

  ASSERT_TRUE(fs::exists(frames / "forward_000005.png"));
  ASSERT_TRUE(fs::exists(frames / "downward_000010.png"));
  std::ifstream in(frames / "forward_000005.json");
  const auto truth = nlohmann::json::parse(in);
  EXPECT_EQ(truth.at("depth_m_per_undistorted_column").size(), 640u);
  EXPECT_NEAR(truth.at("capture_s").get<double>(), 5.0 / 30.0, 1e-9);
  EXPECT_EQ(truth.at("camera").at("distortion_model"), "plumb_bob");
  std::ifstream down(frames / "downward_000010.json");
  const auto shift = nlohmann::json::parse(down).at("shift_from_previous");
  EXPECT_GT(shift.at("dv_px").get<double>(), 0.0) << "driving forward moves the floor down the image";
}

TEST(CliSim, SameSeedSameSummaryDifferentSeedDifferentFrames) {
  auto frameBytes = [](const std::string& seed) {
    const fs::path dir = freshDirectory("sim-seed-" + seed);
    const Result r = run({"sim", "--scenario", "pool", "--duration", "0.1", "--seed", seed,
                          "--frames", dir.string(), "--set", "sim.downward.enabled=false", "--set", "sim.realism=clean"});
    EXPECT_EQ(r.code, 0) << r.err;
    std::ifstream in(dir / "forward_000002.png", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = frameBytes("1");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, frameBytes("1"));
  EXPECT_NE(a, frameBytes("2"));
}

TEST(CliSim, RefusesBadScenariosAndUsage) {
  EXPECT_EQ(run({"sim"}).code, 2) << "--scenario is required";
  EXPECT_EQ(run({"sim", "--scenario", "pool", "--out"}).code, 2) << "--out needs a path";
  const Result unknown = run({"sim", "--scenario", "atlantis"});
  EXPECT_EQ(unknown.code, 1);
  EXPECT_NE(unknown.err.find("atlantis"), std::string::npos);

  const fs::path dir = freshDirectory("sim-bad-scenario");
  const fs::path file = dir / "open.yaml";
  std::ofstream(file) << "walls:\n  - [0, 0]\n  - [3, 0]\n  - [3, 3]\nstart: {x_m: 1, y_m: 1}\n";
  const Result open = run({"sim", "--scenario", file.string()});
  EXPECT_EQ(open.code, 1);
  EXPECT_NE(open.err.find(file.string() + ":2: walls: the polygon is open"), std::string::npos) << open.err;
  EXPECT_TRUE(open.out.empty());

  const Result bad_set = run({"sim", "--scenario", "pool", "--set", "sim.laser.baseline_m=-1"});
  EXPECT_EQ(bad_set.code, 1);
  EXPECT_NE(bad_set.err.find("sim.laser.baseline_m"), std::string::npos);
}

TEST(CliSim, HelpSaysWhatItDoes) {
  const Result r = run({"sim", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
  EXPECT_NE(r.out.find("--out MISSION.mcap records every event"), std::string::npos);
}

}  // namespace
}  // namespace tankside::cli

namespace tankside::cli {
namespace {

TEST(CliSim, RecordsAMissionLogThatInfoReadsBack) {
  const fs::path dir = freshDirectory("sim-mission");
  const std::string path = (dir / "trial.mcap").string();
  const std::vector<std::string> args = {"sim", "--scenario", "paper-room", "--duration", "0.5", "--seed", "3",
                                         "--out", path, "--set", "sim.floor.texel_m=0.002", "--set", "sim.realism=clean"};
  const Result first = run(args);
  ASSERT_EQ(first.code, 0) << first.err;
  const auto summary = nlohmann::json::parse(first.out);
  const int recorded = summary.at("events_recorded");
  EXPECT_GT(recorded, 30);
  EXPECT_EQ(summary.at("log_files").size(), 1u);

  const Result info = run({"info", path});
  ASSERT_EQ(info.code, 0) << info.err;
  const auto log = nlohmann::json::parse(info.out);
  EXPECT_TRUE(log.at("summary_present").get<bool>());
  EXPECT_TRUE(log.at("problems").empty());
  // Every event, plus the two calibration messages and the tank's outline each file starts with.
  EXPECT_EQ(log.at("messages").get<int>(), recorded + 3);
  std::vector<std::string> problems;
  const auto outline = core::log::readLoggedTankOutline(core::log::McapReader::open(path), &problems);
  EXPECT_TRUE(problems.empty());
  const core::Scenario scenario =
      core::loadScenarioFile(core::resolveScenario("paper-room", core::bundledScenarioDirectories()));
  ASSERT_EQ(outline.size(), 1u + scenario.pillars_m.size());
  EXPECT_EQ(outline.front(), scenario.walls_m);

  // The same seed records the same bytes.
  const std::string again = (dir / "again.mcap").string();
  std::vector<std::string> args_again = args;
  args_again[8] = again;
  ASSERT_EQ(run(args_again).code, 0);
  std::ifstream a(path, std::ios::binary);
  std::ifstream b(again, std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string bytes_b((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(bytes_a.empty());
  EXPECT_TRUE(bytes_a == bytes_b);
}

TEST(CliSim, UnwritableMissionLogIsBadInput) {
  const Result r = run({"sim", "--scenario", "paper-room", "--duration", "0.1", "--out", "/nonexistent-dir/x.mcap"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent-dir/x.mcap"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tankside::cli
