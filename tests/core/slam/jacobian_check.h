#pragma once
// Central-difference Jacobians for the SLAM model tests. Rows listed in `angular_rows` are
// differenced through wrapAngle, so outputs near +-pi do not jump by 2 pi.

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/angle.h"

namespace tankside::core::testing {

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> numericJacobian(
    const std::function<Eigen::Matrix<double, Rows, 1>(const Eigen::Matrix<double, Cols, 1>&)>& f,
    const Eigen::Matrix<double, Cols, 1>& x, const std::vector<int>& angular_rows = {}) {
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, Rows, Cols> jacobian;
  for (int c = 0; c < Cols; ++c) {
    Eigen::Matrix<double, Cols, 1> plus = x;
    Eigen::Matrix<double, Cols, 1> minus = x;
    plus(c) += kStep;
    minus(c) -= kStep;
    Eigen::Matrix<double, Rows, 1> diff = f(plus) - f(minus);
    for (const int r : angular_rows) diff(r) = wrapAngle(diff(r));
    jacobian.col(c) = diff / (2.0 * kStep);
  }
  return jacobian;
}

}  // namespace tankside::core::testing
