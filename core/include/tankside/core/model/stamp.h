#pragma once
// Time stamps in integer nanoseconds.
//
// Every sensor event carries two of them: the capture stamp (when the sensor took the
// measurement, on the vehicle's clock) and the receive stamp (when the station got it).
// Filters order and integrate by capture time; link statistics use the difference.

#include <cmath>
#include <compare>
#include <cstdint>
#include <string>

namespace tankside::core {

class Stamp {
 public:
  constexpr Stamp() = default;

  static constexpr Stamp fromNanoseconds(std::int64_t ns) { return Stamp(ns); }
  // Rounds to the nearest nanosecond. Throws std::invalid_argument when `s` is not finite or
  // does not fit in 64-bit nanoseconds (about +-292 years).
  static Stamp fromSeconds(double s);

  constexpr std::int64_t nanoseconds() const { return ns_; }
  constexpr double seconds() const { return static_cast<double>(ns_) * 1e-9; }

  constexpr auto operator<=>(const Stamp&) const = default;

  // A duration is a Stamp difference expressed in nanoseconds.
  constexpr std::int64_t operator-(Stamp other) const { return ns_ - other.ns_; }
  constexpr Stamp operator+(std::int64_t duration_ns) const { return Stamp(ns_ + duration_ns); }

  // "12.345678901" seconds with nanosecond digits, for logs and messages.
  std::string toString() const;

 private:
  constexpr explicit Stamp(std::int64_t ns) : ns_(ns) {}
  std::int64_t ns_ = 0;
};

constexpr double nanosecondsToSeconds(std::int64_t duration_ns) {
  return static_cast<double>(duration_ns) * 1e-9;
}

}  // namespace tankside::core
