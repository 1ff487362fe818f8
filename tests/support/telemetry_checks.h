#pragma once
// What the link tests look for in a vehicle's telemetry (the vehicle's clock, nanoseconds).

#include <cstdint>
#include <optional>
#include <vector>

#include "tankside/link.pb.h"

namespace tankside::testing {

// The first report at or after `since_ns` with zero thrust on every axis: when the vehicle
// had stopped after a station let go (a kill, a lost focus).
inline std::optional<link::Telemetry> firstZeroThrustSince(const std::vector<link::Telemetry>& telemetry,
                                                           std::int64_t since_ns) {
  for (const link::Telemetry& t : telemetry) {
    if (t.timestamp_ns() >= since_ns && t.surge() == 0.0 && t.sway() == 0.0 && t.yaw_rate() == 0.0) return t;
  }
  return std::nullopt;
}

}  // namespace tankside::testing
