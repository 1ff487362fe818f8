#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command_line.h"
#include "number_arguments.h"
#include "tankside/core/camera/image_file.h"
#include "tankside/core/model/input_file.h"
#include "subcommands.h"
#include "tankside/core/camera/camera_calibration_file.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli calibrate --pattern chessboard --rows R --cols C --square-m S\n"
    "                              [--out CAMERA.yaml] [--k3] IMAGES...\n\n"
    "Computes a camera's intrinsics and plumb_bob distortion from pictures of a printed\n"
    "checkerboard (at least 3 in which the board is found; 10-20 from varied angles and\n"
    "distances covering the whole image are better). R and C count the INNER corners (where\n"
    "four squares meet) down and across the board; S is the side of one square in metres.\n"
    "k3 is held at 0 unless --k3 is given (it over-fits with few images).\n"
    "Prints {\"image_width\",\"image_height\",\"rms_px\",\"camera_matrix\":[9],\n"
    "\"distortion_coefficients\":[k1,k2,p1,p2,k3],\"images\":[{\"file\",\"found\",\"rms_px\"}],\"out\"}\n"
    "and with --out writes a ROS camera_info YAML that `laser --calib` reads.\n";

int innerCornerCount(const CommandLine& command_line, const char* name) {
  if (!command_line.has(name)) throw UsageError(std::string("calibrate: ") + name + " is required");
  // Inner corners of the pattern along one side.
  return static_cast<int>(wholeNumberOption(command_line, "calibrate", name, 0, 2, 1000));
}

}  // namespace

int runCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine command_line("calibrate", {{"--pattern", true, false},
                                         {"--rows", true, false},
                                         {"--cols", true, false},
                                         {"--square-m", true, false},
                                         {"--out", true, false},
                                         {"--k3", false, false}});
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  const auto pattern = command_line.value("--pattern");
  if (!pattern || *pattern != "chessboard") {
    throw UsageError("calibrate: --pattern chessboard is required (the only pattern supported)");
  }
  const int rows = innerCornerCount(command_line, "--rows");
  const int cols = innerCornerCount(command_line, "--cols");
  const auto square_text = command_line.value("--square-m");
  if (!square_text) throw UsageError("calibrate: --square-m is required");
  double square_m = 0.0;
  try {
    std::size_t used = 0;
    square_m = std::stod(*square_text, &used);
    if (used != square_text->size()) square_m = 0.0;
  } catch (const std::exception&) {
    square_m = 0.0;
  }
  if (!(square_m > 0.0 && square_m < 10.0)) {
    throw UsageError("calibrate: --square-m '" + core::excerpt(*square_text) + "' must be a length in metres in (0, 10)");
  }
  command_line.requirePositionals(1, 100000, "checkerboard images");

  const cv::Size board(cols, rows);
  std::vector<cv::Point3f> corners_m;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      corners_m.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.0f);
    }
  }
  cv::Size size;
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::string> used_files;
  nlohmann::json images = nlohmann::json::array();
  for (const std::string& path : command_line.positionals()) {
    cv::Mat grey;
    try {
      grey = core::readImageFile(path, cv::IMREAD_GRAYSCALE);
    } catch (const std::exception& e) {
      err << "tankside-cli calibrate: " << core::excerpt(e.what(), 300) << "\n";
      return kExitBadInput;
    }
    // The corner search needs room for the board: a square of a few pixels per inner corner.
    constexpr int kMinPixelsPerSquare = 4;
    if (grey.cols < (cols + 1) * kMinPixelsPerSquare || grey.rows < (rows + 1) * kMinPixelsPerSquare) {
      err << "tankside-cli calibrate: " << path << ": the image is " << grey.cols << "x" << grey.rows
          << ", too small for a " << rows << "x" << cols << " inner-corner board (at least "
          << (cols + 1) * kMinPixelsPerSquare << "x" << (rows + 1) * kMinPixelsPerSquare << ")\n";
      return kExitBadInput;
    }
    if (size.empty()) size = grey.size();
    if (grey.size() != size) {
      err << "tankside-cli calibrate: " << path << ": the image is " << grey.cols << "x" << grey.rows
          << " but the first one is " << size.width << "x" << size.height << "\n";
      return kExitBadInput;
    }
    std::vector<cv::Point2f> found;
    bool ok = false;
    try {
      ok = cv::findChessboardCorners(grey, board, found,
                                     cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (ok) {
        cv::cornerSubPix(grey, found, cv::Size(5, 5), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      }
    } catch (const cv::Exception&) {
      // OpenCV's assertion text names its own internals, not the user's input.
      err << "tankside-cli calibrate: " << path << ": the board search failed on this " << grey.cols
          << "x" << grey.rows << " image; is it a picture of a " << rows << "x" << cols
          << " inner-corner chessboard?\n";
      return kExitBadInput;
    }
    if (!ok) {
      images.push_back({{"file", path}, {"found", false}, {"rms_px", nullptr}});
      continue;
    }
    object_points.push_back(corners_m);
    image_points.push_back(found);
    used_files.push_back(path);
    images.push_back({{"file", path}, {"found", true}, {"rms_px", nullptr}});
  }
  if (image_points.size() < 3) {
    err << "tankside-cli calibrate: the " << rows << "x" << cols << " inner-corner board was found in "
        << image_points.size() << " of " << command_line.positionals().size()
        << " images; at least 3 are needed (check --rows and --cols: they count inner corners)\n";
    return kExitBadInput;
  }

  cv::Mat camera_matrix = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat distortion = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rotations;
  std::vector<cv::Mat> translations;
  const int flags = command_line.has("--k3") ? 0 : cv::CALIB_FIX_K3;
  double rms = 0.0;
  try {
    rms = cv::calibrateCamera(object_points, image_points, size, camera_matrix, distortion, rotations,
                              translations, flags);
  } catch (const cv::Exception&) {
    err << "tankside-cli calibrate: the calibration did not converge on the " << image_points.size()
        << " images where the board was found (too few views, or all from one angle?)\n";
    return kExitBadInput;
  }
  if (!std::isfinite(rms)) {
    err << "tankside-cli calibrate: the calibration gave no finite error; the views do not constrain it\n";
    return kExitBadInput;
  }
  // Per image, the RMS distance between the corners found and the calibrated model's.
  std::size_t used = 0;
  for (auto& entry : images) {
    if (!entry["found"].get<bool>()) continue;
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object_points[used], rotations[used], translations[used], camera_matrix, distortion, projected);
    double sum = 0.0;
    for (std::size_t i = 0; i < projected.size(); ++i) {
      const cv::Point2f d = projected[i] - image_points[used][i];
      sum += d.x * d.x + d.y * d.y;
    }
    entry["rms_px"] = std::sqrt(sum / static_cast<double>(projected.size()));
    ++used;
  }

  core::CameraIntrinsics intrinsics;
  intrinsics.width_px = size.width;
  intrinsics.height_px = size.height;
  intrinsics.fx_px = camera_matrix.at<double>(0, 0);
  intrinsics.fy_px = camera_matrix.at<double>(1, 1);
  intrinsics.cx_px = camera_matrix.at<double>(0, 2);
  intrinsics.cy_px = camera_matrix.at<double>(1, 2);
  const double* d = distortion.ptr<double>(0);
  const core::PlumbBobDistortion plumb_bob{d[0], d[1], d[2], d[3], d[4]};
  const core::CameraModel model(intrinsics, plumb_bob);

  nlohmann::json result = {
      {"image_width", size.width},
      {"image_height", size.height},
      {"rms_px", rms},
      {"camera_matrix", {intrinsics.fx_px, 0.0, intrinsics.cx_px, 0.0, intrinsics.fy_px, intrinsics.cy_px, 0.0, 0.0, 1.0}},
      {"distortion_coefficients", {d[0], d[1], d[2], d[3], d[4]}},
      {"images", images},
      {"out", nullptr}};
  if (const auto out_path = command_line.value("--out")) {
    const std::vector<std::string>& given = command_line.positionals();
    core::writeRosCameraInfo(*out_path, model, "camera",
                             std::vector<std::filesystem::path>(given.begin(), given.end()));
    result["out"] = *out_path;
  }
  out << result.dump() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
