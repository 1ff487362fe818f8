#include "frame_pair.h"

#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "tankside/core/camera/image_file.h"
#include "tankside/core/vo/prepared_frame.h"

namespace tankside::cli {

namespace {

cv::Mat readImage(const std::string& path) {
  // Header first (size limits), then decoding; errors name the path once.
  cv::Mat image = core::readImageFile(path, cv::IMREAD_UNCHANGED);
  if (image.depth() != CV_8U) throw std::runtime_error(path + ": only 8-bit images are used");
  return image;
}

std::string sizeText(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

}  // namespace

FramePairMeasurement measureFramePair(const std::string& previous_path,
                                      const std::string& current_path,
                                      const core::VoOptions& options,
                                      const std::optional<core::ShiftPrior>& prior) {
  const cv::Mat previous = readImage(previous_path);
  const cv::Mat current = readImage(current_path);
  if (previous.size() != current.size()) {
    throw std::runtime_error("the images differ in size: " + previous_path + " is " +
                             sizeText(previous) + ", " + current_path + " is " + sizeText(current));
  }
  const auto started = std::chrono::steady_clock::now();
  FramePairMeasurement measurement;
  try {
    const core::PreparedFrame a = core::prepareFrame(previous, options);
    const core::PreparedFrame b = core::prepareFrame(current, options);
    measurement.shift = core::estimateShift(a, b, options, std::nullopt, prior);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(previous_path + ", " + current_path + ": " + e.what());
  }
  measurement.motion = core::bodyMotionFromShift(measurement.shift, options);
  measurement.elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return measurement;
}

nlohmann::json measurementJson(const FramePairMeasurement& m, const core::VoOptions& options) {
  nlohmann::json result = {
      {"du_px", m.shift.du_px},
      {"dv_px", m.shift.dv_px},
      {"dx_m", m.motion.delta_m.x()},
      {"dy_m", m.motion.delta_m.y()},
      {"score", m.shift.score},
      {"valid", m.shift.valid},
      {"elapsed_ms", m.elapsed_ms},
      {"method", core::voMethodName(options.method)},
      {"dtheta_rad", m.shift.dtheta_rad},
      {"peak_ratio", m.shift.peak_ratio},
      {"texture_dn", m.shift.texture_dn},
      {"covariance_px2",
       {m.shift.covariance_px2(0, 0), m.shift.covariance_px2(0, 1), m.shift.covariance_px2(1, 1)}}};
  if (!m.shift.valid) result["reason"] = m.shift.reason;
  return result;
}

}  // namespace tankside::cli
