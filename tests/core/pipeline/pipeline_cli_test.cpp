// tankside-cli slam on a mission log (the whole pipeline from its images) and eval.
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;

TEST(CliSlamMission, RunsTheWholePipelineFromTheLogsImages) {
  const fs::path dir = freshDirectory("slam-mission");
  const std::string log = (dir / "trial.mcap").string();
  ASSERT_EQ(run({"sim", "--scenario", "paper-room", "--duration", "12", "--seed", "3", "--set", "sim.realism=clean", "--out", log}).code, 0);
  const Result r = run({"slam", log, "--filter", "ekf", "--init-from-truth", "--trajectory", (dir / "t.csv").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json.at("filter"), "ekf");
  EXPECT_LT(json.at("final_error_m").get<double>(), 0.05);
  const auto& pipeline = json.at("pipeline");
  EXPECT_EQ(pipeline.at("forward_frames"), pipeline.at("downward_frames"));
  EXPECT_GT(pipeline.at("forward_frames").get<int>(), 300);
  EXPECT_EQ(pipeline.at("forward_frames_refused"), 0);
  EXPECT_GT(pipeline.at("mean_valid_segments").get<double>(), 20.0);
  EXPECT_GT(pipeline.at("vo_increments").get<int>(), 300);
  EXPECT_TRUE(fs::exists(dir / "t.csv"));

  // A file that is neither kind of log is refused with its name.
  const Result bad = run({"slam", (dir / "t.csv").string(), "--filter", "ekf"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("expected a .rblog text log or a .mcap mission log"), std::string::npos) << bad.err;
}

TEST(CliEval, OneShortSeedPerFilter) {
  const Result r = run({"eval", "--scenario", "paper-room", "--seeds", "2", "--duration", "4", "--jobs", "2",
                        "--set", "sim.realism=clean", "--filter", "ekf", "--filter", "deadreckon"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json.at("runs").size(), 4u);
  for (const auto& run : json.at("runs")) {
    EXPECT_LT(run.at("max_error_m").get<double>(), 0.05) << run.dump();
    EXPECT_GT(run.at("distance_m").get<double>(), 0.05);
  }
  EXPECT_TRUE(json.at("summary").at("ekf").at("final_error_m").at("median").is_number());
  // The same seeds give the same numbers, however many jobs run them (all but the timing).
  const Result again = run({"eval", "--scenario", "paper-room", "--seeds", "2", "--duration", "4", "--jobs", "1",
                            "--set", "sim.realism=clean", "--filter", "ekf", "--filter", "deadreckon"});
  ASSERT_EQ(again.code, 0) << again.err;
  auto untimed = [](nlohmann::json runs) {
    for (auto& run : runs) run.erase("runtime_s");
    return runs;
  };
  EXPECT_EQ(untimed(nlohmann::json::parse(again.out).at("runs")), untimed(json.at("runs")));

  EXPECT_EQ(run({"eval", "--scenario", "paper-room"}).code, 2);
  EXPECT_EQ(run({"eval", "--scenario", "paper-room", "--seeds", "1", "--filter", "kalman"}).code, 2);
  EXPECT_EQ(run({"eval", "--scenario", "atlantis", "--seeds", "1"}).code, 1);
}

}  // namespace
}  // namespace tankside::cli
