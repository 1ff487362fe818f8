#include "tankside/core/eval/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "tankside/core/model/angle.h"

namespace tankside::core {

std::optional<Pose2> interpolateTruth(const std::vector<TruthSample>& truth, double t_s) {
  if (truth.empty() || t_s < truth.front().t_s || t_s > truth.back().t_s) return std::nullopt;
  const auto after = std::lower_bound(truth.begin(), truth.end(), t_s,
                                      [](const TruthSample& s, double t) { return s.t_s < t; });
  if (after == truth.begin() || after->t_s == t_s) return after->world_from_body;
  const TruthSample& b = *after;
  const TruthSample& a = *(after - 1);
  const double span = b.t_s - a.t_s;
  const double f = span > 0.0 ? (t_s - a.t_s) / span : 0.0;
  const Pose2& pa = a.world_from_body;
  const Pose2& pb = b.world_from_body;
  return Pose2(pa.x() + f * (pb.x() - pa.x()), pa.y() + f * (pb.y() - pa.y()),
               pa.theta() + f * wrapAngle(pb.theta() - pa.theta()));
}

Pose2 bestRigidAlignment(const std::vector<Eigen::Vector2d>& estimated,
                         const std::vector<Eigen::Vector2d>& truth) {
  if (estimated.size() != truth.size() || estimated.size() < 2) {
    throw std::invalid_argument("rigid alignment needs two equally long lists of >= 2 points");
  }
  Eigen::Vector2d ce = Eigen::Vector2d::Zero();
  Eigen::Vector2d ct = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < estimated.size(); ++i) {
    ce += estimated[i];
    ct += truth[i];
  }
  ce /= static_cast<double>(estimated.size());
  ct /= static_cast<double>(truth.size());
  // The rotation maximising sum (R e_i) . t_i over centred points has a closed form in 2D.
  double cos_term = 0.0;
  double sin_term = 0.0;
  for (std::size_t i = 0; i < estimated.size(); ++i) {
    const Eigen::Vector2d e = estimated[i] - ce;
    const Eigen::Vector2d t = truth[i] - ct;
    cos_term += e.x() * t.x() + e.y() * t.y();
    sin_term += e.x() * t.y() - e.y() * t.x();
  }
  const double angle = std::atan2(sin_term, cos_term);
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const Eigen::Vector2d rotated_ce(c * ce.x() - s * ce.y(), s * ce.x() + c * ce.y());
  const Eigen::Vector2d translation = ct - rotated_ce;
  return Pose2(translation.x(), translation.y(), angle);
}

TrajectoryMetrics evaluateTrajectory(const std::vector<TrajectoryRow>& rows,
                                     const std::vector<TruthSample>& truth) {
  TrajectoryMetrics m;
  std::vector<Eigen::Vector2d> estimated;
  std::vector<Eigen::Vector2d> reference;
  double sum_sq = 0.0;
  double max_error = 0.0;
  double final_error = 0.0;
  double nees_sum = 0.0;
  for (const TrajectoryRow& row : rows) {
    const auto true_pose = interpolateTruth(truth, row.t_s);
    if (!true_pose) continue;
    const Eigen::Vector2d e = true_pose->translation() - row.world_from_body.translation();
    const double error = e.norm();
    sum_sq += error * error;
    max_error = std::max(max_error, error);
    final_error = error;
    estimated.push_back(row.world_from_body.translation());
    reference.push_back(true_pose->translation());
    const Eigen::LLT<Eigen::Matrix3d> llt(row.covariance);
    if (llt.info() == Eigen::Success && row.covariance.diagonal().minCoeff() > 1e-18) {
      const Eigen::Vector3d full(e.x(), e.y(), wrapAngle(true_pose->theta() - row.world_from_body.theta()));
      nees_sum += full.dot(llt.solve(full));
      ++m.nees_rows;
    }
  }
  m.compared_rows = estimated.size();
  if (estimated.empty()) return m;
  const double n = static_cast<double>(estimated.size());
  m.rmse_unaligned_m = std::sqrt(sum_sq / n);
  m.max_error_m = max_error;
  m.final_error_m = final_error;
  if (m.nees_rows > 0) m.nees_mean = nees_sum / static_cast<double>(m.nees_rows);
  if (estimated.size() >= 2) {
    const Pose2 align = bestRigidAlignment(estimated, reference);
    double aligned_sq = 0.0;
    for (std::size_t i = 0; i < estimated.size(); ++i) {
      aligned_sq += (align.transformFrom(estimated[i]) - reference[i]).squaredNorm();
    }
    m.ate_rmse_m = std::sqrt(aligned_sq / n);
  }
  return m;
}

}  // namespace tankside::core
