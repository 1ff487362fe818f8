#include "tankside/core/laser/laser_options.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tankside/core/laser/laser_parameters.h"

namespace tankside::core {


const char* laserMethodName(LaserMethod method) {
  return method == LaserMethod::kPaper ? "paper" : "refined";
}

void LaserRangefinderOptions::check() const {
  checkLaserRanges(*this);  // each value alone, against its `laser.*` spec
  if (!(min_depth_m < max_depth_m)) {
    throw std::invalid_argument("laser.min_depth_m " + std::to_string(min_depth_m) +
                                " m must be below laser.max_depth_m " + std::to_string(max_depth_m) + " m");
  }
}

}  // namespace tankside::core
