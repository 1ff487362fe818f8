#include "tankside/core/model/pose2.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tankside/core/model/angle.h"

namespace tankside::core {

Pose2::Pose2(double x_m, double y_m, double theta_rad)
    : x_m_(x_m), y_m_(y_m), theta_rad_(wrapAngle(theta_rad)) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(theta_rad)) {
    throw std::invalid_argument("Pose2: non-finite component (" + std::to_string(x_m) + ", " +
                                std::to_string(y_m) + ", " + std::to_string(theta_rad) + ")");
  }
}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = std::cos(theta_rad_);
  const double s = std::sin(theta_rad_);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::compose(const Pose2& other, Eigen::Matrix3d* d_this,
                     Eigen::Matrix3d* d_other) const {
  const double c = std::cos(theta_rad_);
  const double s = std::sin(theta_rad_);
  const double bx = other.x_m_;
  const double by = other.y_m_;
  if (d_this != nullptr) {
    *d_this << 1.0, 0.0, -s * bx - c * by,  //
        0.0, 1.0, c * bx - s * by,          //
        0.0, 0.0, 1.0;
  }
  if (d_other != nullptr) {
    *d_other << c, -s, 0.0,  //
        s, c, 0.0,           //
        0.0, 0.0, 1.0;
  }
  return Pose2(x_m_ + c * bx - s * by, y_m_ + s * bx + c * by, theta_rad_ + other.theta_rad_);
}

Pose2 Pose2::inverse(Eigen::Matrix3d* d_this) const {
  const double c = std::cos(theta_rad_);
  const double s = std::sin(theta_rad_);
  if (d_this != nullptr) {
    *d_this << -c, -s, s * x_m_ - c * y_m_,  //
        s, -c, c * x_m_ + s * y_m_,          //
        0.0, 0.0, -1.0;
  }
  return Pose2(-c * x_m_ - s * y_m_, s * x_m_ - c * y_m_, -theta_rad_);
}

Pose2 Pose2::between(const Pose2& other, Eigen::Matrix3d* d_this,
                     Eigen::Matrix3d* d_other) const {
  const double c = std::cos(theta_rad_);
  const double s = std::sin(theta_rad_);
  const double dx = other.x_m_ - x_m_;
  const double dy = other.y_m_ - y_m_;
  if (d_this != nullptr) {
    *d_this << -c, -s, -s * dx + c * dy,  //
        s, -c, -c * dx - s * dy,          //
        0.0, 0.0, -1.0;
  }
  if (d_other != nullptr) {
    *d_other << c, s, 0.0,  //
        -s, c, 0.0,         //
        0.0, 0.0, 1.0;
  }
  return Pose2(c * dx + s * dy, -s * dx + c * dy, other.theta_rad_ - theta_rad_);
}

Eigen::Vector2d Pose2::transformFrom(const Eigen::Vector2d& p_b, Eigen::Matrix<double, 2, 3>* d_pose,
                                     Eigen::Matrix2d* d_point) const {
  const double c = std::cos(theta_rad_);
  const double s = std::sin(theta_rad_);
  if (d_pose != nullptr) {
    *d_pose << 1.0, 0.0, -s * p_b.x() - c * p_b.y(),  //
        0.0, 1.0, c * p_b.x() - s * p_b.y();
  }
  if (d_point != nullptr) {
    *d_point << c, -s, s, c;
  }
  return {x_m_ + c * p_b.x() - s * p_b.y(), y_m_ + s * p_b.x() + c * p_b.y()};
}

Eigen::Vector2d Pose2::transformTo(const Eigen::Vector2d& p_a, Eigen::Matrix<double, 2, 3>* d_pose,
                                   Eigen::Matrix2d* d_point) const {
  const double c = std::cos(theta_rad_);
  const double s = std::sin(theta_rad_);
  const double dx = p_a.x() - x_m_;
  const double dy = p_a.y() - y_m_;
  if (d_pose != nullptr) {
    *d_pose << -c, -s, -s * dx + c * dy,  //
        s, -c, -c * dx - s * dy;
  }
  if (d_point != nullptr) {
    *d_point << c, s, -s, c;
  }
  return {c * dx + s * dy, -s * dx + c * dy};
}

bool Pose2::isApprox(const Pose2& other, double tolerance) const {
  return std::abs(x_m_ - other.x_m_) <= tolerance && std::abs(y_m_ - other.y_m_) <= tolerance &&
         std::abs(wrapAngle(theta_rad_ - other.theta_rad_)) <= tolerance;
}

}  // namespace tankside::core
