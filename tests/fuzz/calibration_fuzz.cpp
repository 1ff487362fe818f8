// libFuzzer target: arbitrary bytes as a camera calibration file (ROS camera_info YAML, or
// OpenCV FileStorage YAML/XML, told apart by content). The reader may refuse only with
// CalibrationFileError naming the source; a crash, a hang, an OpenCV exception escaping raw or
// any other exception is a bug. A calibration it accepts must give a usable camera: a
// positive image size and finite, positive focal lengths.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tankside/core/camera/camera_calibration_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tankside::core::CameraModel camera = tankside::core::parseCameraCalibration(text, "fuzz.yaml");
    const tankside::core::CameraIntrinsics& k = camera.intrinsics();
    if (k.width_px <= 0 || k.height_px <= 0 || !(k.fx_px > 0.0) || !(k.fy_px > 0.0) ||
        !std::isfinite(k.fx_px) || !std::isfinite(k.fy_px) || !std::isfinite(k.cx_px) ||
        !std::isfinite(k.cy_px)) {
      std::fprintf(stderr, "accepted an unusable camera: %dx%d fx %g fy %g\n", k.width_px,
                   k.height_px, k.fx_px, k.fy_px);
      std::abort();
    }
  } catch (const tankside::core::CalibrationFileError& e) {
    const std::string message = e.what();
    if (message.rfind("fuzz.yaml", 0) != 0 || message.size() > 200 + 32) {
      std::fprintf(stderr, "reason that does not name the source or is too long: %.300s\n",
                   message.c_str());
      std::abort();
    }
  }
  return 0;
}
