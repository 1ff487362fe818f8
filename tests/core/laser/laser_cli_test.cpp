// tankside-cli laser, laser-study and calibrate, run in-process as outside tools would run
// the binary, on frames and checkerboard pictures rendered by the simulator.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../laser/rendered_laser_frame.h"
#include "cli_run.h"
#include "tankside/core/camera/camera_calibration_file.h"
#include "tankside/core/sim/checkerboard_renderer.h"

namespace tankside::cli {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CliLaser, MeasuresARenderedWallAsFormatsSays) {
  const fs::path dir = freshDirectory("cli-laser");
  const auto frame = core::testing::renderWall(core::ForwardCameraOptions::clean(), 1.6);
  const fs::path image = dir / "wall.png";
  ASSERT_TRUE(cv::imwrite(image.string(), frame.image));
  const Result r = run({"laser", image.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_EQ(json.at("segments").size(), 23u);
  EXPECT_EQ(json.at("method"), "refined");
  EXPECT_TRUE(json.at("elapsed_ms").is_number());
  double previous_bearing = 10.0;
  for (const auto& s : json.at("segments")) {
    for (const char* key : {"index", "bearing_rad", "depth_m", "range_m", "valid", "upper_row_px", "lower_row_px",
                            "separation_px", "sigma_m"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    EXPECT_LT(s.at("bearing_rad").get<double>(), previous_bearing);
    previous_bearing = s.at("bearing_rad").get<double>();
    ASSERT_TRUE(s.at("valid").get<bool>()) << s.dump();
    EXPECT_NEAR(s.at("depth_m").get<double>(), 1.6, 0.02);
  }
  // The paper's method on the same frame, and a parameter change through --set.
  const Result paper = run({"laser", image.string(), "--set", "laser.method=paper", "--set", "laser.segments=11"});
  ASSERT_EQ(paper.code, 0) << paper.err;
  const auto paper_json = nlohmann::json::parse(paper.out);
  EXPECT_EQ(paper_json.at("method"), "paper");
  EXPECT_EQ(paper_json.at("segments").size(), 11u);
}

TEST(CliLaser, ADarkFrameGivesReasonsNotRanges) {
  const fs::path dir = freshDirectory("cli-laser-dark");
  const fs::path image = dir / "dark.png";
  ASSERT_TRUE(cv::imwrite(image.string(), cv::Mat::zeros(480, 640, CV_8UC3)));
  const Result r = run({"laser", image.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json.at("valid_segments"), 0);
  for (const auto& s : json.at("segments")) {
    EXPECT_FALSE(s.at("valid").get<bool>());
    EXPECT_TRUE(s.at("depth_m").is_null());
    EXPECT_TRUE(s.at("reason") == "no_line" || s.at("reason") == "outside_image") << s.dump();
  }
}

TEST(CliLaser, BadInputIsRefusedWithAReason) {
  const fs::path dir = freshDirectory("cli-laser-bad");
  writeText(dir / "notes.png", "this is not an image\n");
  Result r = run({"laser", (dir / "notes.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not an image"), std::string::npos) << r.err;

  r = run({"laser", (dir / "missing.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;

  ASSERT_TRUE(cv::imwrite((dir / "small.png").string(), cv::Mat::zeros(240, 320, CV_8UC3)));
  r = run({"laser", (dir / "small.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("320x240 but the calibration is for 640x480"), std::string::npos) << r.err;

  writeText(dir / "cam.yaml", "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [1, 2]}\n");
  r = run({"laser", (dir / "small.png").string(), "--calib", (dir / "cam.yaml").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cam.yaml:3: camera_matrix.data"), std::string::npos) << r.err;

  r = run({"laser", (dir / "small.png").string(), "--set", "laser.segments=-3"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("laser.segments"), std::string::npos) << r.err;

  EXPECT_EQ(run({"laser"}).code, 2);
  EXPECT_EQ(run({"laser", "a.png", "b.png"}).code, 2);
}

TEST(CliLaserStudy, SmallRunReportsBothMethods) {
  const Result r = run({"laser-study", "--frames", "2", "--dark-frames", "1", "--condition", "clear-water",
                        "--condition", "bright-surface"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_EQ(json.at("conditions").size(), 2u);
  for (const auto& c : json.at("conditions")) {
    EXPECT_GT(c.at("refined").at("scored_segments").get<int>(), 0);
    EXPECT_EQ(c.at("refined").at("lineless_segments"), 23);
    EXPECT_EQ(c.at("refined").at("false_valid"), 0);
  }
  EXPECT_EQ(run({"laser-study", "--condition", "fog"}).code, 2);
  EXPECT_EQ(run({"laser-study", "--frames", "zero"}).code, 2);
}

TEST(CliCalibrate, RecoversTheSimulatedCameraFromCheckerboardPictures) {
  const fs::path dir = freshDirectory("cli-calibrate");
  core::CameraIntrinsics intrinsics{640, 480, 562.0, 560.0, 321.7, 238.2};
  const core::PlumbBobDistortion distortion{-0.28, 0.09, 0.0008, -0.0005, 0.0};
  const core::CameraModel truth(intrinsics, distortion);
  const core::CheckerboardPattern pattern{6, 9, 0.03};
  // Board poses spread over the view and tilted, as a user would hold the board.
  const double poses[][6] = {{0.0, 0.0, 0.0, -0.12, -0.08, 0.45},  {0.3, 0.0, 0.0, -0.12, -0.06, 0.5},
                             {-0.3, 0.0, 0.0, -0.12, -0.1, 0.5},  {0.0, 0.3, 0.0, -0.14, -0.08, 0.5},
                             {0.0, -0.3, 0.0, -0.1, -0.08, 0.5},  {0.2, 0.2, 0.3, -0.25, -0.16, 0.55},
                             {-0.2, 0.25, -0.3, -0.1, -0.1, 0.55}, {0.25, -0.2, 0.2, -0.25, 0.02, 0.55},
                             {-0.25, -0.25, 0.1, 0.0, 0.0, 0.5},
                             // and into each corner of the view, where distortion is strongest
                             {0.1, 0.1, 0.0, 0.02, 0.01, 0.5},   {0.1, -0.1, 0.0, -0.26, 0.01, 0.5},
                             {-0.1, 0.1, 0.0, 0.02, -0.16, 0.5},  {-0.1, -0.1, 0.0, -0.26, -0.16, 0.5}};
  std::vector<std::string> args = {"calibrate", "--pattern", "chessboard", "--rows", "6", "--cols", "9",
                                   "--square-m", "0.03", "--out", (dir / "camera.yaml").string()};
  int index = 0;
  for (const auto& p : poses) {
    Eigen::Isometry3d camera_from_board = Eigen::Isometry3d::Identity();
    camera_from_board.linear() = (Eigen::AngleAxisd(p[0], Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(p[1], Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(p[2], Eigen::Vector3d::UnitZ()))
                                     .toRotationMatrix();
    camera_from_board.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
    const fs::path image = dir / ("board" + std::to_string(index++) + ".png");
    ASSERT_TRUE(cv::imwrite(image.string(), core::renderCheckerboard(truth, pattern, camera_from_board)));
    args.push_back(image.string());
  }
  // A picture without the board is reported and left out, not fatal.
  ASSERT_TRUE(cv::imwrite((dir / "wall.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120))));
  args.push_back((dir / "wall.png").string());

  const Result r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  // Noise-free pictures with sharp edges: the corner finder itself is good to about 0.1 px.
  EXPECT_LT(json.at("rms_px").get<double>(), 0.25);
  const auto& images = json.at("images");
  ASSERT_EQ(images.size(), 14u);
  EXPECT_FALSE(images.back().at("found").get<bool>());
  for (std::size_t i = 0; i + 1 < images.size(); ++i) {
    ASSERT_TRUE(images[i].at("found").get<bool>()) << i;
    EXPECT_LT(images[i].at("rms_px").get<double>(), 0.3) << i;
  }
  const core::CameraModel estimated = core::readCameraCalibration((dir / "camera.yaml").string());
  EXPECT_NEAR(estimated.intrinsics().fx_px, intrinsics.fx_px, 2.0);
  EXPECT_NEAR(estimated.intrinsics().fy_px, intrinsics.fy_px, 2.0);
  EXPECT_NEAR(estimated.intrinsics().cx_px, intrinsics.cx_px, 2.0);
  EXPECT_NEAR(estimated.intrinsics().cy_px, intrinsics.cy_px, 2.0);
  EXPECT_NEAR(estimated.distortion().k1, distortion.k1, 0.02);
  EXPECT_NEAR(estimated.distortion().k2, distortion.k2, 0.05);
  // What matters to the rangefinder: undistorted positions agree to a small fraction of a
  // pixel across the view.
  for (double u : {40.0, 320.0, 600.0}) {
    for (double v : {40.0, 240.0, 440.0}) {
      const Eigen::Vector2d a = truth.undistortToIdealPixel({u, v});
      const Eigen::Vector2d b = estimated.undistortToIdealPixel({u, v});
      EXPECT_LT((a - b).norm(), 1.0) << u << ", " << v;
    }
  }
}

TEST(CliCalibrate, RefusesTooFewBoardsAndBadOptions) {
  const fs::path dir = freshDirectory("cli-calibrate-bad");
  ASSERT_TRUE(cv::imwrite((dir / "wall.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120))));
  Result r = run({"calibrate", "--pattern", "chessboard", "--rows", "6", "--cols", "9", "--square-m", "0.03",
                  (dir / "wall.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("found in 0 of 1 images"), std::string::npos) << r.err;
  EXPECT_EQ(run({"calibrate", "--pattern", "circles", "--rows", "6", "--cols", "9", "--square-m", "0.03", "x.png"}).code, 2);
  EXPECT_EQ(run({"calibrate", "--pattern", "chessboard", "--rows", "1", "--cols", "9", "--square-m", "0.03", "x.png"}).code, 2);
  EXPECT_EQ(run({"calibrate", "--pattern", "chessboard", "--rows", "6", "--cols", "9", "--square-m", "-1", "x.png"}).code, 2);
}

// Hostile inputs: a small file declaring a huge picture, more strips than columns, an image
// too small for the board. Each is refused with a reason of its own, not OpenCV's.
TEST(CliLaser, AnImageDeclaringAHugeSizeIsRefusedFromItsHeader) {
  const fs::path dir = freshDirectory("cli-laser-huge");
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat::zeros(8, 8, CV_8UC3), png));
  for (std::size_t at : {16u, 20u}) {  // IHDR width and height: 20000 each
    png[at] = 0; png[at + 1] = 0; png[at + 2] = 0x4e; png[at + 3] = 0x20;
  }
  std::ofstream(dir / "huge.png", std::ios::binary).write(reinterpret_cast<const char*>(png.data()),
                                                          static_cast<std::streamsize>(png.size()));
  const Result r = run({"laser", (dir / "huge.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("huge.png: png declares 20000x20000 pixels, beyond the limit"), std::string::npos) << r.err;
  const Result vo = run({"vo", (dir / "huge.png").string(), (dir / "huge.png").string()});
  EXPECT_EQ(vo.code, 1);
  EXPECT_NE(vo.err.find("declares 20000x20000"), std::string::npos) << vo.err;
}

TEST(CliLaser, MoreSegmentsThanTheFrameHasColumnsAreRefused) {
  const fs::path dir = freshDirectory("cli-laser-segments");
  const auto frame = core::testing::renderWall(core::ForwardCameraOptions(), 1.6);
  ASSERT_TRUE(cv::imwrite((dir / "wall.png").string(), frame.image));
  for (const char* method : {"refined", "paper"}) {
    const Result r = run({"laser", (dir / "wall.png").string(), "--set", "laser.segments=1000", "--set",
                          std::string("laser.method=") + method});
    EXPECT_EQ(r.code, 1) << method << ": " << r.out.substr(0, 200);
    EXPECT_NE(r.err.find("laser.segments 1000"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the image has 640"), std::string::npos) << r.err;
  }
}

TEST(CliCalibrate, ATinyImageGetsAReasonNotAnOpenCvAssertion) {
  const fs::path dir = freshDirectory("cli-calibrate-tiny");
  ASSERT_TRUE(cv::imwrite((dir / "dot.png").string(), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3))));
  const Result r = run({"calibrate", "--pattern", "chessboard", "--rows", "6", "--cols", "9", "--square-m", "0.03",
                        (dir / "dot.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("dot.png: the image is 1x1, too small for a 6x9 inner-corner board"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("OpenCV"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("ssertion"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 250u) << r.err;
}

}  // namespace
}  // namespace tankside::cli
