#pragma once
// Rigid 2D poses (SE(2)).
//
// A Pose2 `a_from_b` maps coordinates in frame b into frame a: p_a = R(theta) * p_b + t.
// World frame: x/y in the plane; theta counter-clockwise from +x, always wrapped to (-pi, pi].
// Body frame: +x forward, +y left.
//
// Jacobians are optional out-parameters next to the function they differentiate. They are with
// respect to the pose parameters (x, y, theta) in that order, i.e. the EKF's state ordering, not
// a Lie-algebra tangent.

#include <Eigen/Core>

namespace tankside::core {

class Pose2 {
 public:
  Pose2() = default;
  // Throws std::invalid_argument when any component is not finite.
  Pose2(double x_m, double y_m, double theta_rad);
  static Pose2 fromVector(const Eigen::Vector3d& v) { return Pose2(v.x(), v.y(), v.z()); }

  double x() const { return x_m_; }
  double y() const { return y_m_; }
  double theta() const { return theta_rad_; }
  Eigen::Vector2d translation() const { return {x_m_, y_m_}; }
  Eigen::Matrix2d rotation() const;
  Eigen::Vector3d vector() const { return {x_m_, y_m_, theta_rad_}; }

  // this * other: if this is a_from_b and other is b_from_c, the result is a_from_c.
  // d_this and d_other are 3x3 Jacobians of the result with respect to each operand.
  Pose2 compose(const Pose2& other, Eigen::Matrix3d* d_this = nullptr,
                Eigen::Matrix3d* d_other = nullptr) const;
  Pose2 operator*(const Pose2& other) const { return compose(other); }

  // b_from_a for this = a_from_b. d_this is the 3x3 Jacobian of the result.
  Pose2 inverse(Eigen::Matrix3d* d_this = nullptr) const;

  // this^-1 * other: the pose of `other` seen from this pose (both in the same parent frame).
  Pose2 between(const Pose2& other, Eigen::Matrix3d* d_this = nullptr,
                Eigen::Matrix3d* d_other = nullptr) const;

  // p_a = this * p_b. d_pose is 2x3, d_point 2x2.
  Eigen::Vector2d transformFrom(const Eigen::Vector2d& p_b,
                                Eigen::Matrix<double, 2, 3>* d_pose = nullptr,
                                Eigen::Matrix2d* d_point = nullptr) const;

  // p_b = this^-1 * p_a, e.g. a world landmark expressed in the body frame.
  Eigen::Vector2d transformTo(const Eigen::Vector2d& p_a,
                              Eigen::Matrix<double, 2, 3>* d_pose = nullptr,
                              Eigen::Matrix2d* d_point = nullptr) const;

  bool isApprox(const Pose2& other, double tolerance = 1e-9) const;

 private:
  double x_m_ = 0.0;
  double y_m_ = 0.0;
  double theta_rad_ = 0.0;
};

}  // namespace tankside::core
