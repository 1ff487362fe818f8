#pragma once
// The offset between the vehicle's clock and the station's, from request round trips, as NTP
// estimates it: the station sends at t1 (its clock), the vehicle receives at t2 and answers
// at t3 (its clock), the station receives at t4. Then
//   offset = ((t2 - t1) + (t3 - t4)) / 2   (vehicle minus station)
//   delay  = (t4 - t1) - (t3 - t2)         (time on the wire, both ways)
// and, whatever the asymmetry of the two directions, the true offset lies within delay / 2
// of the estimate. Of the recent samples the one with the least delay is kept, since
// queueing only ever adds delay.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace tankside::net {

struct ClockOffset {
  std::int64_t offset_ns = 0;       // vehicle clock minus station clock
  std::int64_t uncertainty_ns = 0;  // half the round trip of the sample used
  std::size_t samples = 0;          // samples in the window
};

class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(std::size_t window = 16) : window_(window == 0 ? 1 : window) {}

  // Samples with t4 < t1 or t3 < t2 (clocks that went backwards) are refused: false.
  bool addSample(std::int64_t t1, std::int64_t t2, std::int64_t t3, std::int64_t t4);
  std::optional<ClockOffset> estimate() const;
  // The vehicle started again: its clock may have changed.
  void reset() { samples_.clear(); }

 private:
  struct Sample {
    std::int64_t offset_ns;
    std::int64_t delay_ns;
  };
  std::size_t window_;
  std::deque<Sample> samples_;
};

}  // namespace tankside::net
