#include "tankside/core/scanmatch/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "tankside/core/model/angle.h"
#include "tankside/core/scanmatch/scan_match_parameters.h"

namespace tankside::core {

namespace {

// Fewest points worth matching: below it a scan says nothing reliable about three unknowns.
constexpr std::size_t kMinPoints = 10;


struct Pairing {
  int reference = -1;
  double squared_distance_m2 = 0.0;
};

Pairing nearest(const PreparedScan& reference, const Eigen::Vector2d& p, double max_distance_m) {
  Pairing pairing;
  pairing.reference = reference.nearestWithNormal(p, max_distance_m, &pairing.squared_distance_m2);
  return pairing;
}

// Cells of the nearest-point grid: about the final pairing distance, so a query touches a
// few cells; a scan reaching 80 m in every direction needs 320 x 320 of them.
constexpr double kGridCellM = 0.5;

}  // namespace

PointGrid buildPointGrid(const std::vector<Eigen::Vector2d>& points, const std::vector<Eigen::Vector2d>& normals) {
  PointGrid grid;
  grid.cell_m = kGridCellM;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (normals[i].isZero()) continue;
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  if (!(lo.x() <= hi.x())) return grid;  // no point with a normal
  grid.origin_m = lo;
  grid.columns = static_cast<int>(std::floor((hi.x() - lo.x()) / grid.cell_m)) + 1;
  grid.rows = static_cast<int>(std::floor((hi.y() - lo.y()) / grid.cell_m)) + 1;
  const auto cells = static_cast<std::size_t>(grid.columns) * static_cast<std::size_t>(grid.rows);
  std::vector<int> cell_of(points.size(), -1);
  grid.cell_start.assign(cells + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (normals[i].isZero()) continue;
    const int cx = static_cast<int>((points[i].x() - lo.x()) / grid.cell_m);
    const int cy = static_cast<int>((points[i].y() - lo.y()) / grid.cell_m);
    cell_of[i] = cy * grid.columns + cx;
    ++grid.cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) grid.cell_start[c + 1] += grid.cell_start[c];
  grid.point_indices.assign(static_cast<std::size_t>(grid.cell_start[cells]), -1);
  std::vector<int> fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] < 0) continue;
    grid.point_indices[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = static_cast<int>(i);
  }
  return grid;
}

namespace {

// Sum of capped squared point-to-point distances: the coarse heading search's score. The sum
// only grows, so once it is past `give_up_above` (a better candidate's) the rest is not added.
double alignmentCost(const PreparedScan& previous, const PreparedScan& current, const Eigen::Vector3d& xi,
                     double cap_m, double give_up_above) {
  const double c = std::cos(xi.z());
  const double s = std::sin(xi.z());
  double cost = 0.0;
  for (std::size_t i = 0; i < current.points_m.size(); i += 2) {
    const Eigen::Vector2d& p = current.points_m[i];
    const Eigen::Vector2d moved(c * p.x() - s * p.y() + xi.x(), s * p.x() + c * p.y() + xi.y());
    cost += nearest(previous, moved, cap_m).squared_distance_m2;
    if (cost > give_up_above) break;
  }
  return cost;
}

// One Gauss-Newton step of the data (information H, gradient g) with the odometry's prior
// (information L, gradient g_prior), in the coordinates that whiten the prior: there the
// data's information is M = C^-1 H C^-T (L = C C^T) with eigenvalues mu. A direction with mu
// below `degenerate_ratio` is one the scans know less about than the odometry: the step moves
// it to the odometry's value and the covariance keeps the odometry's variance there, instead
// of trusting a match that is free to slide (and slides, with every bias of the pairing). In
// the other directions it is the ordinary step. Also gives the covariance, the smallest mu and
// the number of degenerate directions. A non-finite step when the prior is not positive
// definite.
Eigen::Vector3d degeneracyAwareStep(const Eigen::Matrix3d& H, const Eigen::Vector3d& g, const Eigen::Matrix3d& L,
                                    const Eigen::Vector3d& g_prior, double degenerate_ratio,
                                    Eigen::Matrix3d* covariance, double* weakest = nullptr,
                                    int* degenerate = nullptr) {
  const Eigen::LLT<Eigen::Matrix3d> prior(L);
  if (prior.info() != Eigen::Success) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Matrix3d C = prior.matrixL();
  // M = C^-1 H C^-T
  const Eigen::Matrix3d CinvH = C.triangularView<Eigen::Lower>().solve(H);
  const Eigen::Matrix3d M = C.triangularView<Eigen::Lower>().solve(CinvH.transpose()).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(0.5 * (M + M.transpose()));
  const Eigen::Matrix3d& U = eigen.eigenvectors();
  const Eigen::Vector3d mu = eigen.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector3d whitened_g = U.transpose() * C.triangularView<Eigen::Lower>().solve(g);
  const Eigen::Vector3d whitened_prior = U.transpose() * C.triangularView<Eigen::Lower>().solve(g_prior);
  Eigen::Vector3d y;
  Eigen::Vector3d variance;
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    if (mu(k) < degenerate_ratio) {
      y(k) = -whitened_prior(k);  // the prior's own step: to the odometry's value
      variance(k) = 1.0;          // the odometry's variance
      ++count;
    } else {
      y(k) = -(whitened_g(k) + whitened_prior(k)) / (mu(k) + 1.0);
      variance(k) = 1.0 / (mu(k) + 1.0);
    }
  }
  if (weakest != nullptr) *weakest = mu.minCoeff();
  if (degenerate != nullptr) *degenerate = count;
  // Back from whitened coordinates: delta = C^-T U y, covariance = C^-T U V U^T C^-1.
  const Eigen::Matrix3d back = C.transpose().triangularView<Eigen::Upper>().solve(U);
  if (covariance != nullptr) *covariance = back * variance.asDiagonal() * back.transpose();
  return back * y;
}

}  // namespace

void ScanMatcherOptions::check() const {
  // Each value alone against its `scanmatch.*` spec (scan_match_parameters.cpp), then the combination.
  const ParameterRegistry& specs = scanMatchParameterCatalogue();
  requireParameterValue(specs, "scanmatch.max_iterations", max_iterations);
  requireParameterValue(specs, "scanmatch.shrink_iterations", shrink_iterations);
  requireParameterValue(specs, "scanmatch.normal_neighbours", normal_neighbours);
  requireParameterValue(specs, "scanmatch.min_pairs", min_pairs);
  requireParameterValue(specs, "scanmatch.initial_pair_distance_m", initial_pair_distance_m);
  requireParameterValue(specs, "scanmatch.final_pair_distance_m", final_pair_distance_m);
  requireParameterValue(specs, "scanmatch.heading_search_rad", heading_search_rad);
  requireParameterValue(specs, "scanmatch.heading_search_step_rad", heading_search_step_rad);
  requireParameterValue(specs, "scanmatch.normal_max_distance_m", normal_max_distance_m);
  requireParameterValue(specs, "scanmatch.normal_max_residual_m", normal_max_residual_m);
  requireParameterValue(specs, "scanmatch.point_sigma_m", point_sigma_m);
  requireParameterValue(specs, "scanmatch.robust_scale_m", robust_scale_m);
  requireParameterValue(specs, "scanmatch.max_independent_points", max_independent_points);
  requireParameterValue(specs, "scanmatch.min_paired_fraction", min_paired_fraction);
  requireParameterValue(specs, "scanmatch.max_odometry_mahalanobis2", max_odometry_mahalanobis2);
  requireParameterValue(specs, "scanmatch.degenerate_information_ratio", degenerate_information_ratio);
  requireParameterValue(specs, "scanmatch.prior_conflict_mahalanobis2", prior_conflict_mahalanobis2);
  requireParameterValue(specs, "scanmatch.calibration_window", calibration.window);
  map.check();
  agreement.check();
  calibration.check();
  if (!(final_pair_distance_m <= initial_pair_distance_m)) {
    throw std::invalid_argument("scanmatch.final_pair_distance_m " + std::to_string(final_pair_distance_m) +
                                " m must be at most scanmatch.initial_pair_distance_m " +
                                std::to_string(initial_pair_distance_m) + " m");
  }
}

const char* scanMatchStatusName(ScanMatchStatus status) {
  switch (status) {
    case ScanMatchStatus::kMatched:
      return "matched";
    case ScanMatchStatus::kTooFewPoints:
      return "too_few_points";
    case ScanMatchStatus::kTooFewPairs:
      return "too_few_pairs";
    case ScanMatchStatus::kFarFromOdometry:
      return "far_from_odometry";
    case ScanMatchStatus::kNotPositiveDefinite:
      return "not_positive_definite";
  }
  return "unknown";
}

std::size_t PreparedScan::withNormals() const {
  return static_cast<std::size_t>(
      std::count_if(normals.begin(), normals.end(), [](const Eigen::Vector2d& n) { return !n.isZero(); }));
}

int PreparedScan::nearestWithNormal(const Eigen::Vector2d& p, double max_distance_m,
                                    double* squared_distance_m2) const {
  int best = -1;
  double best_d2 = max_distance_m * max_distance_m;
  if (grid.columns > 0) {
    const auto cellRange = [&](double v, double origin, int count, int* first, int* last) {
      *first = std::max(0, static_cast<int>(std::floor((v - max_distance_m - origin) / grid.cell_m)));
      *last = std::min(count - 1, static_cast<int>(std::floor((v + max_distance_m - origin) / grid.cell_m)));
    };
    int x0 = 0;
    int x1 = 0;
    int y0 = 0;
    int y1 = 0;
    cellRange(p.x(), grid.origin_m.x(), grid.columns, &x0, &x1);
    cellRange(p.y(), grid.origin_m.y(), grid.rows, &y0, &y1);
    const auto searchCell = [&](int cx, int cy) {
      const auto cell = static_cast<std::size_t>(cy * grid.columns + cx);
      for (int k = grid.cell_start[cell]; k < grid.cell_start[cell + 1]; ++k) {
        const int j = grid.point_indices[static_cast<std::size_t>(k)];
        const double d2 = (points_m[static_cast<std::size_t>(j)] - p).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = j;
        }
      }
    };
    // The cell holding p first: what it finds bounds the search, and a cell wholly farther
    // from p than the nearest point so far cannot hold a nearer one.
    const Eigen::Vector2d local = (p - grid.origin_m) / grid.cell_m;
    const int home_x = static_cast<int>(std::floor(local.x()));
    const int home_y = static_cast<int>(std::floor(local.y()));
    const bool home_inside = home_x >= x0 && home_x <= x1 && home_y >= y0 && home_y <= y1;
    if (home_inside) searchCell(home_x, home_y);
    for (int cy = y0; cy <= y1; ++cy) {
      const double gap_y = grid.cell_m * std::max({0.0, cy - local.y(), local.y() - (cy + 1)});
      if (gap_y * gap_y >= best_d2) continue;
      for (int cx = x0; cx <= x1; ++cx) {
        if (home_inside && cx == home_x && cy == home_y) continue;
        const double gap_x = grid.cell_m * std::max({0.0, cx - local.x(), local.x() - (cx + 1)});
        if (gap_x * gap_x + gap_y * gap_y >= best_d2) continue;
        searchCell(cx, cy);
      }
    }
  }
  if (squared_distance_m2 != nullptr) *squared_distance_m2 = best_d2;
  return best;
}

ScanMatcher::ScanMatcher(ScanMatcherOptions options) : options_(options) { options_.check(); }

PreparedScan ScanMatcher::prepare(const RangeScan& scan) const {
  // Valid readings in scan order, so that neighbours in the vector are neighbouring beams.
  std::vector<std::size_t> beam;
  PreparedScan prepared;
  for (std::size_t i = 0; i < scan.readings.size(); ++i) {
    const RangeReading& r = scan.readings[i];
    if (!r.valid || !std::isfinite(r.range_m) || !std::isfinite(r.bearing_rad)) continue;
    beam.push_back(i);
    prepared.points_m.push_back(scan.pointOf(i));
  }
  const auto n = static_cast<std::ptrdiff_t>(prepared.points_m.size());
  prepared.normals.assign(prepared.points_m.size(), Eigen::Vector2d::Zero());
  prepared.normal_variances_rad2.assign(prepared.points_m.size(), 0.0);
  const auto half = static_cast<std::ptrdiff_t>(options_.normal_neighbours);
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& centre = prepared.points_m[static_cast<std::size_t>(i)];
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int count = 0;
    std::vector<Eigen::Vector2d> near;
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(0, i - half); k <= std::min(n - 1, i + half); ++k) {
      const auto ks = static_cast<std::size_t>(k);
      // Neighbours in the vector may be beams apart where readings were invalid.
      const auto beams_apart = static_cast<std::ptrdiff_t>(beam[ks] > beam[static_cast<std::size_t>(i)]
                                                               ? beam[ks] - beam[static_cast<std::size_t>(i)]
                                                               : beam[static_cast<std::size_t>(i)] - beam[ks]);
      if (beams_apart > half) continue;
      if ((prepared.points_m[ks] - centre).norm() > options_.normal_max_distance_m) continue;
      near.push_back(prepared.points_m[ks]);
      mean += prepared.points_m[ks];
      ++count;
    }
    if (count < 3) continue;
    mean /= count;
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const Eigen::Vector2d& p : near) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
    // Smallest eigenvalue / count = mean squared residual across the fitted line.
    if (eigen.eigenvalues()(0) / count > options_.normal_max_residual_m * options_.normal_max_residual_m) {
      continue;
    }
    prepared.normals[static_cast<std::size_t>(i)] = eigen.eigenvectors().col(0).normalized();
    // The fitted direction's variance: the points' variance across the line (at least the
    // point noise) over their spread along it.
    const double across = std::max(options_.point_sigma_m * options_.point_sigma_m,
                                   eigen.eigenvalues()(0) / std::max(1, count - 2));
    prepared.normal_variances_rad2[static_cast<std::size_t>(i)] =
        across / std::max(eigen.eigenvalues()(1), 1e-12);
  }
  prepared.grid = buildPointGrid(prepared.points_m, prepared.normals);
  return prepared;
}

ScanMatch ScanMatcher::match(const PreparedScan& previous, const PreparedScan& current,
                             const PoseIncrement& odometry) const {
  return match(previous, current, odometry, odometry.covariance);
}

ScanMatch ScanMatcher::match(const PreparedScan& previous, const PreparedScan& current, const PoseIncrement& odometry,
                             const Eigen::Matrix3d& plausibility_covariance) const {
  ScanMatch first = solve(previous, current, odometry, plausibility_covariance);
  // A prior tighter than the odometry's model is right about the odometry's usual error, not
  // about its rare large ones (a wheel slipping on a threshold, a bump): where the match
  // ends far outside it, this is one of those, and the match is made again from the model.
  const bool tighter = !odometry.covariance.isApprox(plausibility_covariance);
  const bool conflict = first.status == ScanMatchStatus::kMatched || first.status == ScanMatchStatus::kFarFromOdometry;
  if (!tighter || !conflict || first.prior_mahalanobis2 <= options_.prior_conflict_mahalanobis2) return first;
  ScanMatch second = solve(previous, current, PoseIncrement{odometry.delta, plausibility_covariance},
                           plausibility_covariance);
  second.from_model_prior = true;
  return second;
}

ScanMatch ScanMatcher::solve(const PreparedScan& previous, const PreparedScan& current, const PoseIncrement& odometry,
                             const Eigen::Matrix3d& plausibility_covariance) const {
  ScanMatch result;
  result.increment = odometry;
  result.prior_covariance = odometry.covariance;
  if (current.points_m.size() < kMinPoints || previous.withNormals() < kMinPoints) return result;

  const Eigen::Vector3d prior = odometry.delta.vector();
  const Eigen::LDLT<Eigen::Matrix3d> prior_ldlt(odometry.covariance);
  if (prior_ldlt.info() != Eigen::Success || !(prior_ldlt.vectorD().array() > 0.0).all()) {
    throw std::invalid_argument("scan matcher: the odometry prior's covariance is not positive definite");
  }
  const Eigen::Matrix3d prior_information = prior_ldlt.solve(Eigen::Matrix3d::Identity());
  auto priorDifference = [&prior](const Eigen::Vector3d& xi) {
    Eigen::Vector3d d = xi - prior;
    d.z() = wrapAngle(d.z());
    return d;
  };

  Eigen::Vector3d xi = prior;
  if (options_.heading_search_rad > 0.0) {
    double best_cost = std::numeric_limits<double>::infinity();
    double best_offset = 0.0;
    const int steps = static_cast<int>(std::floor(options_.heading_search_rad / options_.heading_search_step_rad));
    // From the odometry's heading outwards, so that a good alignment found early lets the
    // worse ones further out stop adding their cost as soon as they are beaten.
    for (int n = 0; n <= 2 * steps; ++n) {
      const int k = n % 2 == 0 ? n / 2 : -(n + 1) / 2;
      const double offset = k * options_.heading_search_step_rad;
      const Eigen::Vector3d candidate(prior.x(), prior.y(), prior.z() + offset);
      const double cost =
          alignmentCost(previous, current, candidate, options_.final_pair_distance_m, best_cost + 1e-12);
      // Ties go to the smaller offset: the odometry is the better guess when walls agree.
      if (cost < best_cost - 1e-12 || (cost <= best_cost + 1e-12 && std::abs(offset) < std::abs(best_offset))) {
        best_cost = cost;
        best_offset = offset;
      }
    }
    xi.z() += best_offset;
  }

  const double inv_sigma2 = 1.0 / (options_.point_sigma_m * options_.point_sigma_m);
  const double c2 = options_.robust_scale_m * options_.robust_scale_m;
  Eigen::Matrix3d data_hessian = Eigen::Matrix3d::Zero();
  Eigen::Vector3d data_gradient = Eigen::Vector3d::Zero();
  double residual_sum2 = 0.0;
  int paired = 0;
  for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
    const double shrink =
        options_.shrink_iterations > 0
            ? std::max(0.0, 1.0 - static_cast<double>(iteration) / options_.shrink_iterations)
            : 0.0;
    const double pair_distance =
        options_.final_pair_distance_m + (options_.initial_pair_distance_m - options_.final_pair_distance_m) * shrink;
    const double c = std::cos(xi.z());
    const double s = std::sin(xi.z());
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    residual_sum2 = 0.0;
    paired = 0;
    for (const Eigen::Vector2d& p : current.points_m) {
      const Eigen::Vector2d moved(c * p.x() - s * p.y() + xi.x(), s * p.x() + c * p.y() + xi.y());
      const Pairing pair = nearest(previous, moved, pair_distance);
      if (pair.reference < 0) continue;
      const auto ref = static_cast<std::size_t>(pair.reference);
      const Eigen::Vector2d& n = previous.normals[ref];
      const Eigen::Vector2d offset = moved - previous.points_m[ref];
      const double r = n.dot(offset);
      const Eigen::Vector2d d_rotation(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
      const Eigen::Vector3d J(n.x(), n.y(), n.dot(d_rotation));
      // Relative weight of the pair: the point noise over the pair's whole residual variance.
      double relative = 1.0;
      if (options_.normal_uncertainty) {
        const double along = n.x() * offset.y() - n.y() * offset.x();
        relative = 1.0 / (1.0 + along * along * previous.normal_variances_rad2[ref] * inv_sigma2);
      }
      const double w = relative / (1.0 + relative * r * r / c2);  // Cauchy on the normalised residual
      H += w * J * J.transpose();
      g += w * J * r;
      residual_sum2 += r * r;
      ++paired;
    }
    // Count at most max_independent_points points' worth of information.
    const double scale =
        paired > 0 ? inv_sigma2 * std::min(1.0, options_.max_independent_points / paired) : 0.0;
    data_hessian = scale * H;
    const Eigen::Vector3d step =
        degeneracyAwareStep(data_hessian, scale * g, prior_information, prior_information * priorDifference(xi),
                            options_.degenerate_information_ratio, nullptr);
    if (!step.allFinite()) {
      result.status = ScanMatchStatus::kNotPositiveDefinite;
      return result;
    }
    xi += step;
    xi.z() = wrapAngle(xi.z());
    // The data's gradient carried to the new estimate (the residuals are linear in the step).
    data_gradient = scale * g + data_hessian * step;
    result.iterations = iteration + 1;
    const bool shrunk = iteration >= options_.shrink_iterations;
    if (shrunk && step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-6) break;
  }

  result.paired_points = paired;
  result.data_information = data_hessian;
  result.data_gradient = data_gradient;
  result.rms_residual_m = paired > 0 ? std::sqrt(residual_sum2 / paired) : 0.0;
  if (paired < options_.min_pairs ||
      static_cast<double>(paired) < options_.min_paired_fraction * static_cast<double>(current.points_m.size())) {
    result.status = ScanMatchStatus::kTooFewPairs;
    return result;
  }
  Eigen::Matrix3d covariance;
  const Eigen::Vector3d unused = degeneracyAwareStep(data_hessian, Eigen::Vector3d::Zero(), prior_information,
                                                     Eigen::Vector3d::Zero(), options_.degenerate_information_ratio,
                                                     &covariance, &result.weakest_information_ratio,
                                                     &result.degenerate_directions);
  if (!unused.allFinite() || !covariance.allFinite()) {
    result.status = ScanMatchStatus::kNotPositiveDefinite;
    return result;
  }
  const Eigen::Vector3d difference = priorDifference(xi);
  const Eigen::LDLT<Eigen::Matrix3d> plausibility(plausibility_covariance);
  if (plausibility.info() != Eigen::Success || !(plausibility.vectorD().array() > 0.0).all()) {
    throw std::invalid_argument("scan matcher: the odometry's plausibility covariance is not positive definite");
  }
  result.odometry_mahalanobis2 = difference.dot(plausibility.solve(difference));
  result.prior_mahalanobis2 = difference.dot(prior_information * difference);
  if (result.odometry_mahalanobis2 > options_.max_odometry_mahalanobis2) {
    result.status = ScanMatchStatus::kFarFromOdometry;
    return result;
  }
  result.status = ScanMatchStatus::kMatched;
  result.increment.delta = Pose2::fromVector(xi);
  result.increment.covariance = 0.5 * (covariance + covariance.transpose());
  return result;
}

}  // namespace tankside::core
