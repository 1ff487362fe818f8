#include "tankside/core/model/angle.h"

#include <cmath>

namespace tankside::core {

double wrapAngle(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  // std::remainder gives [-pi, pi]; the half-open interval keeps +pi and maps -pi onto it.
  double r = std::remainder(angle_rad, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

}  // namespace tankside::core
