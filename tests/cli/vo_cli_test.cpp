// tankside-cli vo, vo-scale and deadreckon: results, and every way they refuse bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_run.h"
#include "vo_pairs.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;

class VoCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Below this build's own tree: two builds' suites running at once must not share files.
    dir_ = freshDirectory("vo-cli-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    pair_ = test::simulatorFloorPairs(1, 21, {0.05, 0.5}).front();
    cv::imwrite(path("previous.png"), pair_.previous);
    cv::imwrite(path("current.png"), pair_.current);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  test::ShiftPair pair_;
};

TEST_F(VoCliTest, PrintsTheShiftAndBodyMotionOfAPair) {
  const Result r = run({"vo", path("previous.png"), path("current.png")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  for (const char* key : {"du_px", "dv_px", "dx_m", "dy_m", "score", "valid", "elapsed_ms"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_TRUE(json.at("valid").get<bool>());
  EXPECT_NEAR(json.at("du_px").get<double>(), pair_.du_px, 0.1);
  EXPECT_NEAR(json.at("dv_px").get<double>(), pair_.dv_px, 0.1);
  // Eq. 14 with the default 1 mm per pixel and axes x = +v, y = +u.
  EXPECT_NEAR(json.at("dx_m").get<double>(), 0.001 * json.at("dv_px").get<double>(), 1e-12);
  EXPECT_NEAR(json.at("dy_m").get<double>(), 0.001 * json.at("du_px").get<double>(), 1e-12);
}

TEST_F(VoCliTest, ParametersChangeTheMethodAndScale) {
  const Result r = run({"vo", path("previous.png"), path("current.png"), "--set", "vo.method=paper",
                        "--set", "vo.scale_m_per_px=0.002"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json.at("method"), "paper");
  EXPECT_EQ(std::fmod(json.at("du_px").get<double>(), 4.0), 0.0);
  EXPECT_NEAR(json.at("dx_m").get<double>(), 0.002 * json.at("dv_px").get<double>(), 1e-12);
  EXPECT_EQ(
      run({"vo", path("previous.png"), path("current.png"), "--set", "vo.resample_factor=99"}).code,
      1);
}

TEST_F(VoCliTest, ATexturelessPairIsReportedInvalidWithItsReason) {
  cv::imwrite(path("flat.png"), cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  const Result r = run({"vo", path("flat.png"), path("flat.png")});
  EXPECT_EQ(r.code, 1);
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_FALSE(json.at("valid").get<bool>());
  EXPECT_NE(json.at("reason").get<std::string>().find("texture"), std::string::npos);
  EXPECT_NE(r.err.find("texture"), std::string::npos) << r.err;
}

TEST_F(VoCliTest, RefusesImagesOfDifferentSizesAndUnreadableFiles) {
  cv::Mat small;
  cv::resize(pair_.current, small, cv::Size(320, 240));
  cv::imwrite(path("small.png"), small);
  const Result sizes = run({"vo", path("previous.png"), path("small.png")});
  EXPECT_EQ(sizes.code, 1);
  EXPECT_NE(sizes.err.find("differ in size"), std::string::npos) << sizes.err;
  EXPECT_NE(sizes.err.find("640x480"), std::string::npos) << sizes.err;
  EXPECT_TRUE(sizes.out.empty());

  std::ofstream(path("junk.png")) << "not an image";
  const Result junk = run({"vo", path("junk.png"), path("current.png")});
  EXPECT_EQ(junk.code, 1);
  EXPECT_NE(junk.err.find("junk.png"), std::string::npos) << junk.err;
  const Result missing = run({"vo", path("previous.png"), path("nowhere.png")});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nowhere.png"), std::string::npos) << missing.err;

  cv::imwrite(path("tiny.png"), cv::Mat(20, 20, CV_8UC1, cv::Scalar(3)));
  const Result tiny = run({"vo", path("tiny.png"), path("tiny.png")});
  EXPECT_EQ(tiny.code, 1);
  EXPECT_NE(tiny.err.find("too small"), std::string::npos) << tiny.err;
}

TEST_F(VoCliTest, BadUsageExitsTwo) {
  EXPECT_EQ(run({"vo", path("previous.png")}).code, 2);
  EXPECT_EQ(run({"vo", path("previous.png"), path("current.png"), "--frobnicate"}).code, 2);
  EXPECT_EQ(run({"vo-scale", path("previous.png"), path("current.png")}).code, 2);
  EXPECT_EQ(run({"vo-scale", "--distance-m", "-1", path("previous.png"), path("current.png")}).code,
            2);
  EXPECT_EQ(
      run({"vo-scale", "--distance-m", "abc", path("previous.png"), path("current.png")}).code, 2);
  EXPECT_EQ(run({"deadreckon"}).code, 2);
  EXPECT_EQ(run({"vo", "--help"}).code, 0);
  EXPECT_EQ(run({"vo-scale", "--help"}).code, 0);
  EXPECT_EQ(run({"deadreckon", "--help"}).code, 0);
}

TEST_F(VoCliTest, PredictIsAPriorOnTheShift) {
  const std::string prior = std::to_string(pair_.du_px + 0.8) + "," + std::to_string(pair_.dv_px - 0.6) + ",1";
  const Result r = run({"vo", path("previous.png"), path("current.png"), "--predict", prior});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_NEAR(json.at("du_px").get<double>(), pair_.du_px, 0.1);
  EXPECT_NEAR(json.at("dv_px").get<double>(), pair_.dv_px, 0.1);
  // A prediction 20 px off with a 1 px sigma admits no alignment near the true shift.
  const std::string off = std::to_string(pair_.du_px + 20.0) + "," + std::to_string(pair_.dv_px) + ",1";
  const Result far = run({"vo", path("previous.png"), path("current.png"), "--predict", off});
  EXPECT_EQ(far.code, 1);
  EXPECT_NE(far.err.find("predicted shift"), std::string::npos) << far.err;
  for (const char* bad : {"1", "1,2,3,4", "a,b", "1,2,0", "1,2,-1", "nan,0", "1,,2"}) {
    EXPECT_EQ(run({"vo", path("previous.png"), path("current.png"), "--predict", bad}).code, 2) << bad;
  }
}

TEST_F(VoCliTest, VoScaleMeasuresTheScaleAndWritesAPreset) {
  // The vehicle moved by the pair's true shift at 1 mm per pixel: that distance in metres.
  const double shift_px = std::hypot(pair_.du_px, pair_.dv_px);
  const double distance_m = 0.0025 * shift_px;  // as if each pixel were 2.5 mm
  const Result r = run({"vo-scale", "--distance-m", std::to_string(distance_m),
                        path("previous.png"), path("current.png"), "--out", path("scale.yaml")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_NEAR(json.at("scale_m_per_px").get<double>(), 0.0025, 0.0025 * 0.005);
  const Result check = run({"params", "--params", path("scale.yaml")});
  ASSERT_EQ(check.code, 0) << check.err;
  // The parsed document is held: a range-for over a member of a temporary would read freed memory.
  const auto listed = nlohmann::json::parse(check.out);
  int scale_entries = 0;
  for (const auto& p : listed.at("parameters")) {
    if (p.at("name") == "vo.scale_m_per_px") {
      EXPECT_NEAR(p.at("value").get<double>(), 0.0025, 0.0025 * 0.005);
      ++scale_entries;
    }
  }
  EXPECT_EQ(scale_entries, 1);
  cv::imwrite(path("flat.png"), cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  const Result flat = run({"vo-scale", "--distance-m", "0.1", path("flat.png"), path("flat.png")});
  EXPECT_EQ(flat.code, 1);
  EXPECT_NE(flat.err.find("texture"), std::string::npos) << flat.err;
}

TEST_F(VoCliTest, DeadreckonIntegratesASimulatedTrialWithSlamsMetrics) {
  const Result sim = run({"sim", "--scenario", "paper-room", "--duration", "4", "--seed", "3",
                          "--set", "sim.forward.enabled=false", "--set", "sim.realism=clean", "--out", path("trial.mcap")});
  ASSERT_EQ(sim.code, 0) << sim.err;
  const Result r =
      run({"deadreckon", path("trial.mcap"), "--init-from-truth", "--trajectory", path("t.csv")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  for (const char* key : {"filter", "steps", "runtime_s", "ate_rmse_m", "rmse_unaligned_m",
                          "max_error_m", "final_error_m", "nees_mean"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_EQ(json.at("filter"), "deadreckon");
  EXPECT_GT(json.at("vo").at("increments").get<int>(), 100);
  EXPECT_GT(json.at("distance_m").get<double>(), 0.1);
  EXPECT_LT(json.at("final_error_m").get<double>(), 0.02 * json.at("distance_m").get<double>());
  std::ifstream csv(path("t.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,x,y,theta");

  const Result junk = run({"deadreckon", path("previous.png")});
  EXPECT_EQ(junk.code, 1);
  EXPECT_NE(junk.err.find("previous.png"), std::string::npos) << junk.err;
}

}  // namespace
}  // namespace tankside::cli
