#include "tankside/core/model/reading_check.h"

#include <cmath>
#include <sstream>
#include <type_traits>

namespace tankside::core {

namespace {

class Checker {
 public:
  explicit Checker(const char* kind) : kind_(kind) {}

  // A quantity that must be finite and within the magnitude limit.
  void value(const char* field, double v) {
    if (why_) return;
    if (!std::isfinite(v)) {
      fail(field, v, "is not finite");
    } else if (std::abs(v) > kMaxReadingMagnitude) {
      fail(field, v, "is beyond the limit of 1e6");
    }
  }
  void nonNegative(const char* field, double v) {
    value(field, v);
    if (!why_ && v < 0.0) fail(field, v, "is negative");
  }
  void count(const char* field, std::size_t n) {
    if (!why_ && n > kMaxReadingsPerEvent) {
      why_ = std::string(kind_) + ": " + std::to_string(n) + " " + field +
             ", more than the limit of " + std::to_string(kMaxReadingsPerEvent);
    }
  }
  void id(int v) {
    if (!why_ && (v < 0 || v > kMaxLandmarkId)) {
      why_ = std::string(kind_) + ": landmark id " + std::to_string(v) + " is not in [0, " +
             std::to_string(kMaxLandmarkId) + "]";
    }
  }
  void pose(const char* x, const char* y, const char* theta, const Pose2& p) {
    value(x, p.x());
    value(y, p.y());
    value(theta, p.theta());
  }
  void refuse(const char* reason) {
    if (!why_) why_ = std::string(kind_) + ": " + reason;
  }
  std::optional<std::string> result() const { return why_; }

 private:
  void fail(const char* field, double v, const char* reason) {
    std::ostringstream out;
    out.precision(6);
    out << kind_ << ": " << field << " " << v << " " << reason;
    why_ = out.str();
  }
  const char* kind_;
  std::optional<std::string> why_;
};

}  // namespace

std::optional<std::string> implausibleReading(const SensorEvent& event) {
  Checker c(eventKindName(event));
  std::visit(
      [&c](const auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, ForwardFrame>) {
          if (e.image_bgr.empty()) c.refuse("the image is empty");
        } else if constexpr (std::is_same_v<T, DownwardFrame>) {
          if (e.image.empty()) c.refuse("the image is empty");
        } else if constexpr (std::is_same_v<T, HeadingMeasurement>) {
          c.value("heading_rad", e.heading_rad);
          c.nonNegative("sigma_rad", e.sigma_rad);
        } else if constexpr (std::is_same_v<T, VelocityOdometry>) {
          c.value("forward_mps", e.forward_mps);
          c.value("yaw_rate_radps", e.yaw_rate_radps);
        } else if constexpr (std::is_same_v<T, PoseDeltaOdometry>) {
          c.pose("dx_m", "dy_m", "dtheta_rad", e.previous_from_current);
        } else if constexpr (std::is_same_v<T, TranslationOdometry>) {
          c.value("dx_m", e.delta_m.x());
          c.value("dy_m", e.delta_m.y());
          for (int i = 0; i < 4; ++i) c.value("covariance_m2", e.covariance_m2(i / 2, i % 2));
          if (e.rotation_rad) c.value("dtheta_rad", *e.rotation_rad);
          c.nonNegative("dtheta_variance_rad2", e.rotation_variance_rad2);
        } else if constexpr (std::is_same_v<T, LandmarkSightings>) {
          c.count("sightings", e.sightings.size());
          for (const LandmarkSighting& s : e.sightings) {
            c.nonNegative("range_m", s.range_m);
            c.value("bearing_rad", s.bearing_rad);
            if (s.id) c.id(*s.id);
          }
        } else if constexpr (std::is_same_v<T, RangeScanEvent>) {
          c.count("readings", e.scan.readings.size());
          c.nonNegative("max_range_m", e.scan.max_range_m);
          for (const RangeReading& r : e.scan.readings) {
            c.value("bearing_rad", r.bearing_rad);
            if (r.valid) {
              c.nonNegative("range_m", r.range_m);
              c.nonNegative("sigma_m", r.sigma_m);
            }
          }
        } else if constexpr (std::is_same_v<T, PilotCommand>) {
          c.value("surge", e.surge);
          c.value("sway", e.sway);
          c.value("yaw_rate", e.yaw_rate);
        } else if constexpr (std::is_same_v<T, GroundTruthPose>) {
          c.pose("x_m", "y_m", "theta_rad", e.world_from_body);
        } else {
          static_assert(std::is_same_v<T, GroundTruthLandmark>, "every event kind is checked");
          c.id(e.id);
          c.value("x_m", e.position_m.x());
          c.value("y_m", e.position_m.y());
        }
      },
      event);
  return c.result();
}

}  // namespace tankside::core
