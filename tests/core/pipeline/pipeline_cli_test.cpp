// tankside-cli slam on a mission log (the whole pipeline from its images) and eval.
#include <filesystem>
#include <fstream>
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


// Shards of one evaluation, merged, give the result of one run over all their seeds:
// the same runs (apart from their timing) and exactly the same summary.
TEST(CliEval, MergedShardsEqualOneRun) {
  const fs::path dir = freshDirectory("eval-merge");
  const std::vector<std::string> common = {"--scenario", "paper-room", "--duration", "2", "--set",
                                           "sim.realism=clean", "--filter", "ekf", "--filter", "deadreckon"};
  auto eval = [&](std::vector<std::string> extra, const std::string& file) {
    std::vector<std::string> args = {"eval"};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    std::ofstream(dir / file) << r.out;
    return nlohmann::json::parse(r.out);
  };
  const nlohmann::json whole = eval({"--seeds", "3", "--jobs", "2"}, "whole.json");
  eval({"--seeds", "1", "--first-seed", "3"}, "b.json");
  eval({"--seeds", "2"}, "a.json");
  EXPECT_EQ(whole.at("parameters"), nlohmann::json({{"sim.duration_s", "2.0"}, {"sim.realism", "clean"}}));

  // Given out of order, the merge still lists the seeds in order.
  const Result merged = run({"eval", "--merge", (dir / "b.json").string(), (dir / "a.json").string()});
  ASSERT_EQ(merged.code, 0) << merged.err;
  const nlohmann::json m = nlohmann::json::parse(merged.out);
  auto untimed = [](nlohmann::json result) {
    for (auto& r : result.at("runs")) r.erase("runtime_s");
    return result;
  };
  EXPECT_EQ(untimed(m), untimed(whole));
  EXPECT_EQ(m.at("summary"), whole.at("summary"));
  EXPECT_EQ(m.at("runs").size(), 6u);
  EXPECT_EQ(m.at("seeds"), 3);
  EXPECT_EQ(m.at("first_seed"), 1);

  const Result table = run({"eval", "--merge", (dir / "a.json").string(), (dir / "b.json").string(), "--table"});
  ASSERT_EQ(table.code, 0) << table.err;
  const Result whole_table = run({"eval", "--merge", (dir / "whole.json").string(), "--table"});
  EXPECT_EQ(table.out, whole_table.out);
  EXPECT_NE(table.out.find("3 seeds from 1, scenario paper-room"), std::string::npos) << table.out;

  // A seed in two shards, another parameter set, a file that is no result: refused by name.
  const Result twice = run({"eval", "--merge", (dir / "a.json").string(), (dir / "whole.json").string()});
  EXPECT_EQ(twice.code, 1);
  EXPECT_NE(twice.err.find("seed 1 is in " + (dir / "a.json").string()), std::string::npos) << twice.err;
  const Result other = run({"eval", "--scenario", "paper-room", "--duration", "1.5", "--set", "sim.realism=clean",
                            "--filter", "ekf", "--filter", "deadreckon", "--seeds", "1", "--first-seed", "9"});
  ASSERT_EQ(other.code, 0) << other.err;
  std::ofstream(dir / "other.json") << other.out;
  const Result mixed = run({"eval", "--merge", (dir / "a.json").string(), (dir / "other.json").string()});
  EXPECT_EQ(mixed.code, 1);
  EXPECT_NE(mixed.err.find("other.json: other parameters than"), std::string::npos) << mixed.err;
  std::ofstream(dir / "junk.json") << "{\"runs\": 3";
  const Result junk = run({"eval", "--merge", (dir / "junk.json").string()});
  EXPECT_EQ(junk.code, 1);
  EXPECT_NE(junk.err.find("junk.json: not JSON"), std::string::npos) << junk.err;
  EXPECT_EQ(run({"eval", "--merge"}).code, 2);
  EXPECT_EQ(run({"eval", "--merge", (dir / "a.json").string(), "--seeds", "3"}).code, 2);
}

}  // namespace
}  // namespace tankside::cli
