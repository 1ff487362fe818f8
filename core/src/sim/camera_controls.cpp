#include "tankside/core/sim/camera_controls.h"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "tankside/core/model/input_file.h"

namespace tankside::core {

namespace {

std::optional<bool> onOff(const std::string& value) {
  if (value == "on" || value == "true" || value == "1") return true;
  if (value == "off" || value == "false" || value == "0") return false;
  return std::nullopt;
}

std::optional<double> number(const std::string& value) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(value, &used);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  } catch (const std::out_of_range&) {
    return std::nullopt;
  }
  if (used != value.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool exposureInRange(double v) {
  return v >= CameraControls::kMinExposure && v <= CameraControls::kMaxExposure;
}

}  // namespace

void CameraControls::check() const {
  if (!exposureInRange(forward_exposure)) {
    throw std::invalid_argument("forward_camera.exposure " + std::to_string(forward_exposure) +
                                " is outside [0.05, 20]");
  }
  if (!exposureInRange(downward_exposure)) {
    throw std::invalid_argument("down_camera.exposure " + std::to_string(downward_exposure) +
                                " is outside [0.05, 20]");
  }
}

std::string applyVehicleSetting(CameraControls& controls, const std::string& name,
                                const std::string& value) {
  if (name == "lasers" || name == "lasers.upper" || name == "lasers.lower") {
    const std::optional<bool> on = onOff(value);
    if (!on) return name + ": '" + excerpt(value) + "' is neither on nor off";
    if (name != "lasers.lower") controls.upper_laser_on = *on;
    if (name != "lasers.upper") controls.lower_laser_on = *on;
    return "";
  }
  if (name == "forward_camera.exposure" || name == "down_camera.exposure") {
    const std::optional<double> v = number(value);
    if (!v) return name + ": '" + excerpt(value) + "' is not a number";
    if (!exposureInRange(*v)) return name + ": " + value + " is outside [0.05, 20] (1 = nominal)";
    (name == "forward_camera.exposure" ? controls.forward_exposure : controls.downward_exposure) =
        *v;
    return "";
  }
  return "no setting '" + excerpt(name) + "' (there are " + kVehicleSettingNames + ")";
}

}  // namespace tankside::core
