#pragma once
// Camera calibration files, as users have them: ROS `camera_info` YAML (what the ROS camera
// calibrator and `tankside-cli calibrate` write) and OpenCV FileStorage files (YAML or XML
// with `camera_matrix` and `distortion_coefficients` as opencv-matrix nodes).
//
// Both must give the image size (image_width, image_height) and a plumb_bob model: a 3x3
// camera matrix without skew and 4 or 5 distortion coefficients (k1 k2 p1 p2 [k3]).

#include <stdexcept>
#include <filesystem>
#include <string>
#include <vector>

#include "tankside/core/camera/camera_model.h"

namespace tankside::core {

// A file that cannot be read as a calibration. The message starts with the file name (and
// the line, where the format has one) and names the offending field.
class CalibrationFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads either format, told apart by content (FileStorage files start with "%YAML:" or are
// XML). Throws CalibrationFileError.
CameraModel readCameraCalibration(const std::string& path);
// The same from text already in memory; `source` names it in messages.
CameraModel parseCameraCalibration(const std::string& text, const std::string& source);

// ROS camera_info YAML for `camera`, with an identity rectification and P = [K | 0].
std::string rosCameraInfoYaml(const CameraModel& camera, const std::string& camera_name);
// Writes through a temporary file renamed into place; refuses a `path` that is one of
// `inputs` through any link. Throws CalibrationFileError when the file cannot be written.
void writeRosCameraInfo(const std::string& path, const CameraModel& camera,
                        const std::string& camera_name,
                        const std::vector<std::filesystem::path>& inputs = {});

}  // namespace tankside::core
