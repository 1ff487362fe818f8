#pragma once
// The controls a vehicle's cameras can be set to while it runs (net/PROTOCOL.md, "Vehicle
// settings"): each laser-line generator on or off, and each camera's exposure relative to
// its nominal one (1 = as configured; the light collected, and so every pixel value before
// the sensor's noise, scales with it and clips at 255).
//
// applyVehicleSetting() reads one setting as the request channel carries it (name and value
// as text) into the controls, or says why it cannot.

#include <string>

namespace tankside::core {

struct CameraControls {
  bool upper_laser_on = true;
  bool lower_laser_on = true;
  double forward_exposure = 1.0;
  double downward_exposure = 1.0;

  static constexpr double kMinExposure = 0.05;
  static constexpr double kMaxExposure = 20.0;

  // Throws std::invalid_argument naming the first value out of range.
  void check() const;
  bool operator==(const CameraControls& other) const = default;
};

// The setting names applyVehicleSetting() knows, for messages and help.
inline constexpr const char* kVehicleSettingNames =
    "lasers, lasers.upper, lasers.lower (on|off), forward_camera.exposure, down_camera.exposure "
    "(a number in [0.05, 20], 1 = nominal)";

// Applies setting `name` = `value` to `controls`: an empty string when applied, otherwise
// why not (an unknown name, a value that does not parse or is out of range); `controls` is
// left unchanged then.
std::string applyVehicleSetting(CameraControls& controls, const std::string& name,
                                const std::string& value);

}  // namespace tankside::core
