#pragma once
// Trajectory accuracy against ground truth, as the command line reports it (README, "slam"):
//  - ate_rmse_m: RMSE of position after the best rigid 2D alignment (rotation + translation,
//    no scale) of the estimated positions onto the truth;
//  - rmse_unaligned_m, max_error_m, final_error_m: position errors as estimated;
//  - nees_mean: mean pose NEES e^T P^-1 e (3 dof) over rows with a positive-definite P.
// Each estimated row is compared with the truth linearly interpolated at its time; rows
// outside the truth's time span are not compared. A metric that cannot be computed is empty.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tankside/core/model/pose2.h"
#include "tankside/core/model/trajectory.h"

namespace tankside::core {

struct TrajectoryMetrics {
  std::size_t compared_rows = 0;
  std::optional<double> ate_rmse_m;
  std::optional<double> rmse_unaligned_m;
  std::optional<double> max_error_m;
  std::optional<double> final_error_m;
  std::optional<double> nees_mean;
  std::size_t nees_rows = 0;
};

// Truth must be sorted by time (as logs are).
std::optional<Pose2> interpolateTruth(const std::vector<TruthSample>& truth, double t_s);

TrajectoryMetrics evaluateTrajectory(const std::vector<TrajectoryRow>& rows,
                                     const std::vector<TruthSample>& truth);

// The rigid transform (truth_from_estimate) that best maps `estimated` onto `truth` in the
// least-squares sense. Both lists have the same length >= 2.
Pose2 bestRigidAlignment(const std::vector<Eigen::Vector2d>& estimated,
                         const std::vector<Eigen::Vector2d>& truth);

}  // namespace tankside::core
