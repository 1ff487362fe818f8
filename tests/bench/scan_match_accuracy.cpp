// Accuracy of dense scan matching on a real log: for every pair of consecutive scans whose
// poses the log's truth gives, the error of the matched motion and of the odometry between
// them, against the truth's motion.
//
//   scan_match_accuracy LOG.rblog [--set scanmatch.NAME=VALUE]... [--csv PATH]
//
// A measurement program, not a Google Benchmark and not a test. It prints how many matches
// were used and refused (with their reasons), the median and 90th percentile of the heading
// and position errors per increment, matched and odometry, the mean NEES of the matched
// increments against the truth's (3 degrees of freedom; the truth of a real log is itself an
// estimate, so this is an upper bound) and the time per match. --csv writes one row per match
// (time, outcome, the heading increment of the odometry, of the match and of the truth, the
// match's heading sigma, its squared Mahalanobis distance from the odometry, its weakest
// whitened information and degenerate directions) for a closer look at where a log goes wrong.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/LU>

#include "tankside/core/log/rblog_reader.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/scanmatch/odometry_calibration.h"
#include "tankside/core/scanmatch/scan_match_parameters.h"
#include "tankside/core/slam/slam_parameters.h"

namespace {

using namespace tankside::core;

struct Quantiles {
  double median = 0.0;
  double p90 = 0.0;
};

Quantiles quantilesOf(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)]};
}

int usage() {
  std::fprintf(stderr, "usage: scan_match_accuracy LOG.rblog [--set scanmatch.NAME=VALUE]... [--csv PATH]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  ParameterRegistry registry;
  defineCoreParameters(registry);
  std::optional<ScanMatcher> matcher;
  std::optional<OdometryCalibration> calibration;
  OdometryNoise noise;
  std::vector<SensorEvent> events;
  std::FILE* csv = nullptr;
  try {
    for (int a = 2; a < argc; ++a) {
      const std::string option = argv[a];
      if (a + 1 >= argc) return usage();
      if (option == "--set") {
        registry.applyAssignment(argv[++a]);
      } else if (option == "--csv" && csv == nullptr) {
        csv = std::fopen(argv[++a], "w");
        if (csv == nullptr) {
          std::fprintf(stderr, "scan_match_accuracy: cannot write %s\n", argv[a]);
          return 1;
        }
        std::fprintf(csv, "t_s,status,odometry_dtheta_rad,match_dtheta_rad,truth_dtheta_rad,"
                          "odometry_dx_m,match_dx_m,truth_dx_m,match_sigma_theta_rad,odometry_sigma_theta_rad,"
                          "mahalanobis2,weakest_ratio,degenerate\n");
      } else {
        return usage();
      }
    }
    matcher.emplace(scanMatcherOptionsFrom(registry));
    calibration.emplace(matcher->options().calibration);
    noise = slamRunOptionsFrom(registry).odometry;
    events = readRblogFile(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scan_match_accuracy: %s\n", e.what());
    return 1;
  }
  std::map<double, Pose2> truth;
  for (const SensorEvent& e : events) {
    if (const auto* t = std::get_if<GroundTruthPose>(&e)) truth[t->header.capture.seconds()] = t->world_from_body;
  }

  std::optional<PreparedScan> previous;
  std::optional<double> previous_t;
  std::optional<PoseIncrement> odometry;
  std::optional<double> last_odometry_t;
  std::vector<double> heading_matched, heading_odometry, position_matched, position_odometry;
  std::map<std::string, int> outcomes;
  double nees_sum = 0.0;
  int nees_count = 0;
  // Signed errors summed over the increments: a bias that per-increment magnitudes hide and
  // that the trajectory accumulates (heading, and forward / left travel).
  Eigen::Vector3d drift_matched = Eigen::Vector3d::Zero();
  Eigen::Vector3d drift_odometry = Eigen::Vector3d::Zero();
  double match_s = 0.0;
  int matches = 0;
  for (const SensorEvent& e : events) {
    if (const auto* d = std::get_if<PoseDeltaOdometry>(&e)) {
      const double t = d->header.capture.seconds();
      const PoseIncrement inc = incrementFromDelta(d->previous_from_current, last_odometry_t ? t - *last_odometry_t : 0.0, noise);
      last_odometry_t = t;
      odometry = odometry ? composeIncrements(*odometry, inc) : inc;
      continue;
    }
    const auto* s = std::get_if<RangeScanEvent>(&e);
    if (s == nullptr) continue;
    const double t = s->header.capture.seconds();
    PreparedScan current = matcher->prepare(s->scan);
    if (previous && odometry) {
      const auto start = std::chrono::steady_clock::now();
      // As the SLAM runner does: the prior is the odometry as good as the recent matches say.
      const PoseIncrement prior =
          matcher->options().calibrate_odometry ? calibration->calibrated(*odometry) : *odometry;
      const ScanMatch match = matcher->match(
          *previous, current, prior,
          matcher->options().calibrate_odometry ? calibration->plausibility(*odometry) : odometry->covariance);
      if (matcher->options().calibrate_odometry) calibration->add(*odometry, match);
      match_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ++matches;
      ++outcomes[scanMatchStatusName(match.status)];
      const auto a = truth.find(*previous_t);
      const auto b = truth.find(t);
      if (csv != nullptr) {
        const bool known = a != truth.end() && b != truth.end();
        const Pose2 true_motion = known ? a->second.between(b->second) : Pose2();
        std::fprintf(csv, "%.3f,%s,%.6f,%.6f,%s,%.4f,%.4f,%s,%.6f,%.6f,%.3f,%.4f,%d\n", t,
                     scanMatchStatusName(match.status), odometry->delta.theta(), match.increment.delta.theta(),
                     known ? std::to_string(true_motion.theta()).c_str() : "",
                     odometry->delta.x(), match.increment.delta.x(),
                     known ? std::to_string(true_motion.x()).c_str() : "",
                     std::sqrt(match.increment.covariance(2, 2)), std::sqrt(prior.covariance(2, 2)),
                     match.odometry_mahalanobis2, match.weakest_information_ratio, match.degenerate_directions);
      }
      if (match.matched() && a != truth.end() && b != truth.end()) {
        const Pose2 true_motion = a->second.between(b->second);
        const auto errorOf = [&](const Pose2& estimate) {
          Eigen::Vector3d err = estimate.vector() - true_motion.vector();
          err.z() = wrapAngle(err.z());
          return err;
        };
        const Eigen::Vector3d em = errorOf(match.increment.delta);
        const Eigen::Vector3d eo = errorOf(odometry->delta);
        heading_matched.push_back(std::abs(em.z()));
        heading_odometry.push_back(std::abs(eo.z()));
        position_matched.push_back(em.head<2>().norm());
        position_odometry.push_back(eo.head<2>().norm());
        drift_matched += em;
        drift_odometry += eo;
        nees_sum += em.dot(match.increment.covariance.inverse() * em);
        ++nees_count;
      }
    }
    odometry.reset();
    previous = std::move(current);
    previous_t = t;
  }
  if (csv != nullptr) std::fclose(csv);
  std::printf("%s: %d matches", argv[1], matches);
  for (const auto& [name, count] : outcomes) std::printf(", %s %d", name.c_str(), count);
  std::printf("\n");
  if (nees_count == 0) {
    std::printf("no matched increment has truth at both ends: no errors to report\n");
    return 0;
  }
  const Quantiles hm = quantilesOf(heading_matched), ho = quantilesOf(heading_odometry);
  const Quantiles pm = quantilesOf(position_matched), po = quantilesOf(position_odometry);
  std::printf("| per increment | heading median / p90 (deg) | position median / p90 (mm) |\n|---|---|---|\n");
  std::printf("| matched | %.3f / %.3f | %.1f / %.1f |\n", radiansToDegrees(hm.median), radiansToDegrees(hm.p90),
              1000 * pm.median, 1000 * pm.p90);
  std::printf("| odometry | %.3f / %.3f | %.1f / %.1f |\n", radiansToDegrees(ho.median), radiansToDegrees(ho.p90),
              1000 * po.median, 1000 * po.p90);
  std::printf("summed signed error (heading deg, forward m, left m): matched %.2f, %.3f, %.3f; odometry %.2f, %.3f, %.3f\n",
              radiansToDegrees(drift_matched.z()), drift_matched.x(), drift_matched.y(),
              radiansToDegrees(drift_odometry.z()), drift_odometry.x(), drift_odometry.y());
  if (matcher->options().calibrate_odometry) {
    std::printf("odometry calibration at the end: heading scale %.3f, translation scale %.3f\n",
                calibration->headingScale(), calibration->translationScale());
  }
  std::printf("matched increments' mean NEES against the truth's: %.2f (%d increments); %.3f ms per match\n",
              nees_sum / nees_count, nees_count, 1000.0 * match_s / matches);
  return 0;
}
