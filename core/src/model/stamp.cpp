#include "tankside/core/model/stamp.h"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace tankside::core {

Stamp Stamp::fromSeconds(double s) {
  // 9.2e9 s is where int64 nanoseconds overflow.
  constexpr double kLimitS = 9.2e9;
  if (!std::isfinite(s) || s > kLimitS || s < -kLimitS) {
    throw std::invalid_argument("time stamp " + std::to_string(s) +
                                " s is not finite or out of range");
  }
  return Stamp(static_cast<std::int64_t>(std::llround(s * 1e9)));
}

std::string Stamp::toString() const {
  const std::int64_t whole = ns_ / 1'000'000'000;
  std::int64_t frac = ns_ % 1'000'000'000;
  const bool negative = ns_ < 0;
  if (frac < 0) frac = -frac;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%" PRId64 ".%09" PRId64, negative && whole == 0 ? "-" : "",
                whole, frac);
  return buf;
}

}  // namespace tankside::core
