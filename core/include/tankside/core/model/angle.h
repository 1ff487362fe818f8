#pragma once
// Planar angles in radians.

namespace tankside::core {

inline constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to (-pi, pi]. Non-finite input is returned unchanged (NaN stays NaN), so a
// caller's own validation sees it.
double wrapAngle(double angle_rad);

constexpr double degreesToRadians(double deg) { return deg * kPi / 180.0; }
constexpr double radiansToDegrees(double rad) { return rad * 180.0 / kPi; }

}  // namespace tankside::core
