#include <chrono>
#include <cmath>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "command_line.h"
#include "tankside/core/camera/image_file.h"
#include "tankside/core/model/input_file.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/camera/camera_calibration_file.h"
#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/laser/laser_rangefinder.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/forward_camera_renderer.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli laser IMAGE [--calib CAMERA.yaml] [--params P.yaml] [--set key=value]...\n\n"
    "Measures the distance to the walls from one forward camera frame with the two laser lines.\n"
    "IMAGE: any 8-bit colour image OpenCV reads (PNG, JPEG, ...). CAMERA.yaml: a ROS camera_info\n"
    "YAML or an OpenCV FileStorage calibration; without it, the simulated vehicle's camera.\n"
    "Prints {\"segments\":[{\"index\",\"bearing_rad\",\"depth_m\",\"range_m\",\"valid\",\"reason\",\n"
    "\"upper_row_px\",\"lower_row_px\",\"separation_px\",\"sigma_m\",\"columns_used\"},...],\n"
    "\"method\",\"valid_segments\",\"elapsed_ms\"}, segments left to right; invalid segments say why\n"
    "in \"reason\" (no_line, one_line, ambiguous, inconsistent, out_of_range, outside_image).\n"
    "laser.method=paper runs the seed paper's method as written.\n";

// Rounds to a fixed number of decimals so that the output stays readable.
double rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

nlohmann::json laserScanJson(const core::LaserScan& scan) {
  nlohmann::json segments = nlohmann::json::array();
  for (const core::LaserSegment& s : scan.segments) {
    nlohmann::json j = {{"index", s.index}, {"bearing_rad", rounded(s.bearing_rad, 6)}, {"valid", s.valid()}};
    if (s.valid()) {
      j["depth_m"] = rounded(s.depth_m, 5);
      j["range_m"] = rounded(s.range_m, 5);
      j["sigma_m"] = rounded(s.sigma_m, 5);
    } else {
      j["depth_m"] = nullptr;
      j["range_m"] = nullptr;
      j["sigma_m"] = nullptr;
      j["reason"] = core::segmentValidityName(s.validity);
    }
    if (s.separation_px > 0.0) {
      j["upper_row_px"] = rounded(s.upper_row_px, 3);
      j["lower_row_px"] = rounded(s.lower_row_px, 3);
      j["separation_px"] = rounded(s.separation_px, 3);
    } else {
      j["upper_row_px"] = nullptr;
      j["lower_row_px"] = nullptr;
      j["separation_px"] = nullptr;
    }
    j["columns_used"] = s.columns_used;
    segments.push_back(std::move(j));
  }
  return segments;
}

}  // namespace

int runLaserCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--calib", true, false});
  CommandLine command_line("laser", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one image");
  const std::string& path = command_line.positionals()[0];

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  const core::LaserRangefinderOptions laser_options = core::laserOptionsFrom(registry);

  core::CameraModel camera = core::ForwardCameraOptions().camera();
  if (const auto calib = command_line.value("--calib")) camera = core::readCameraCalibration(*calib);

  cv::Mat image;
  try {
    // The header is checked before decoding: a small file can declare a huge picture.
    image = core::readImageFile(path, cv::IMREAD_COLOR);
  } catch (const std::exception& e) {
    err << "tankside-cli laser: " << core::excerpt(e.what(), 300) << "\n";
    return kExitBadInput;
  }
  const core::CameraIntrinsics& k = camera.intrinsics();
  if (image.cols != k.width_px || image.rows != k.height_px) {
    err << "tankside-cli laser: " << path << ": the image is " << image.cols << "x" << image.rows
        << " but the calibration is for " << k.width_px << "x" << k.height_px << "\n";
    return kExitBadInput;
  }

  core::LaserRangefinder rangefinder(camera, laser_options);
  const auto start = std::chrono::steady_clock::now();
  const core::LaserScan scan = rangefinder.measure(image);
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json result = {{"segments", laserScanJson(scan)},
                           {"method", core::laserMethodName(scan.method)},
                           {"valid_segments", scan.validCount()},
                           {"elapsed_ms", rounded(elapsed_ms, 4)}};
  out << result.dump() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
