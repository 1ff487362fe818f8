#include "tankside/core/scanmatch/odometry_agreement.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tankside/core/model/angle.h"
#include "tankside/core/scanmatch/scan_matcher.h"

namespace tankside::core {
namespace {

PoseIncrement odometryStep() {
  PoseIncrement odometry;
  odometry.delta = Pose2(0.5, 0.0, 0.0);
  odometry.covariance = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal();
  return odometry;
}

ScanMatch matchAt(const PoseIncrement& odometry, const Eigen::Vector3d& offset) {
  ScanMatch match;
  match.status = ScanMatchStatus::kMatched;
  match.increment.delta = Pose2::fromVector(odometry.delta.vector() + offset);
  match.increment.covariance = Eigen::Vector3d(0.01 * 0.01, 0.01 * 0.01, 0.002 * 0.002).asDiagonal();
  return match;
}

TEST(OdometryAgreement, ASteadyDisagreementTheOdometrysModelCannotExplainTripsItAndAgreementClearsIt) {
  OdometryAgreementOptions options;
  options.window = 50;
  OdometryAgreement guard(options);
  std::mt19937_64 rng(40);
  std::normal_distribution<double> unit(0.0, 1.0);
  const PoseIncrement odometry = odometryStep();
  // Matches scattered as the odometry's model says it scatters: never tripped.
  double largest = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d noise(0.05 * unit(rng), 0.05 * unit(rng), 0.02 * unit(rng));
    guard.add(odometry, matchAt(odometry, noise));
    largest = std::max(largest, guard.mahalanobis2());
    EXPECT_FALSE(guard.disagrees()) << "match " << k << ": " << guard.mahalanobis2();
  }
  EXPECT_GT(largest, 0.0);
  // Each match turned one odometry sigma the same way: plausible each time, and summed over
  // the window 50 sigmas against the sqrt(50) = 7 of noise, a 7-sigma disagreement.
  for (int k = 0; k < 50; ++k) guard.add(odometry, matchAt(odometry, {0.0, 0.0, 0.02}));
  EXPECT_TRUE(guard.disagrees()) << guard.mahalanobis2();
  // (While the biased matches fill the window, the noisy ones still in it may take it back
  // below the limit once.)
  const int trips = guard.trips();
  EXPECT_GE(trips, 1);
  EXPECT_LE(trips, 3);
  // A refused match changes nothing.
  ScanMatch refused = matchAt(odometry, {0.0, 0.0, -1.0});
  refused.status = ScanMatchStatus::kFarFromOdometry;
  const double before = guard.mahalanobis2();
  guard.add(odometry, refused);
  EXPECT_DOUBLE_EQ(guard.mahalanobis2(), before);
  // Agreeing again, once the biased matches have left the window, it clears.
  for (int k = 0; k < 50; ++k) guard.add(odometry, matchAt(odometry, Eigen::Vector3d::Zero()));
  EXPECT_FALSE(guard.disagrees()) << guard.mahalanobis2();
  EXPECT_EQ(guard.trips(), trips);
}

TEST(OdometryAgreement, OffByDefaultAndRefusesBadOptions) {
  OdometryAgreement guard{OdometryAgreementOptions{}};
  const PoseIncrement odometry = odometryStep();
  for (int k = 0; k < 100; ++k) guard.add(odometry, matchAt(odometry, {0.0, 0.0, 0.05}));
  EXPECT_FALSE(guard.disagrees());
  OdometryAgreementOptions bad;
  bad.window = -1;
  EXPECT_THROW(OdometryAgreement{bad}, std::invalid_argument);
  bad = {};
  bad.max_mahalanobis2 = 0.0;
  EXPECT_THROW(OdometryAgreement{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
