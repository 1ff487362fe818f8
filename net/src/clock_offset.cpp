#include "tankside/net/clock_offset.h"

namespace tankside::net {

bool ClockOffsetEstimator::addSample(std::int64_t t1, std::int64_t t2, std::int64_t t3, std::int64_t t4) {
  if (t4 < t1 || t3 < t2) return false;
  const std::int64_t delay = (t4 - t1) - (t3 - t2);
  if (delay < 0) return false;  // the vehicle took longer than the whole round trip
  // (t2 - t1) + (t3 - t4), halved without overflowing for clocks far apart.
  const std::int64_t a = t2 - t1;
  const std::int64_t b = t3 - t4;
  samples_.push_back({a / 2 + b / 2 + (a % 2 + b % 2) / 2, delay});
  while (samples_.size() > window_) samples_.pop_front();
  return true;
}

std::optional<ClockOffset> ClockOffsetEstimator::estimate() const {
  if (samples_.empty()) return std::nullopt;
  const Sample* best = &samples_.front();
  for (const Sample& s : samples_) {
    if (s.delay_ns < best->delay_ns) best = &s;
  }
  return ClockOffset{best->offset_ns, (best->delay_ns + 1) / 2, samples_.size()};
}

}  // namespace tankside::net
