#include "tankside/core/slam/ekf_slam.h"

#include <algorithm>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "simulated_sighting.h"

#include "tankside/core/model/angle.h"
#include "tankside/core/slam/range_bearing_model.h"

namespace tankside::core {
namespace {

using testing::sighting;

Eigen::Matrix3d smallCovariance() { return Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal(); }

// The textbook dense update of covariance P with one range-bearing sighting of noise Q whose
// Jacobians are Hp (pose) and Hl (the landmark at state index `landmark_index`):
// K = P H^T S^-1, P' = (I - K H) P (I - K H)^T + K Q K^T.
struct DenseUpdate {
  Eigen::MatrixXd K;
  Eigen::MatrixXd P;
};
DenseUpdate denseUpdate(const Eigen::MatrixXd& P, const Eigen::Matrix<double, 2, 3>& Hp, const Eigen::Matrix2d& Hl,
                        Eigen::Index landmark_index, const Eigen::Matrix2d& Q) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, P.rows());
  H.leftCols<3>() = Hp;
  H.block<2, 2>(0, landmark_index) = Hl;
  const Eigen::MatrixXd S = H * P * H.transpose() + Q;
  DenseUpdate u;
  u.K = P * H.transpose() * S.inverse();
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(P.rows(), P.cols()) - u.K * H;
  u.P = I_KH * P * I_KH.transpose() + u.K * Q * u.K.transpose();
  return u;
}

TEST(EkfSlam, SparseJosephUpdateEqualsTheTextbookDenseUpdate) {
  EkfSlamOptions options;
  EkfSlam ekf(options, Pose2(0.2, -0.1, 0.3), Eigen::Vector3d(0.04, 0.03, 0.01).asDiagonal());
  std::mt19937 rng(3);
  const Pose2 truth(0.2, -0.1, 0.3);
  for (const Eigen::Vector2d& m : {Eigen::Vector2d(3, 1), Eigen::Vector2d(2, -2), Eigen::Vector2d(-1, 3)}) {
    ekf.augment(sighting(truth, m, 0.1, 0.02, rng), 0);
  }
  ekf.predict(incrementFromDelta(Pose2(0.5, 0.05, 0.1), 1.0, OdometryNoise{}));

  const Eigen::MatrixXd P = ekf.covariance();
  Eigen::VectorXd x(ekf.dimension());
  x.head<3>() = ekf.pose().vector();
  for (int j = 0; j < ekf.landmarkCount(); ++j) x.segment<2>(3 + 2 * j) = ekf.landmarkPosition(j);

  const Observation obs = sighting(Pose2(0.7, 0.0, 0.4), Eigen::Vector2d(2, -2), 0.1, 0.02, rng);
  // Dense reference: full H.
  Eigen::Matrix<double, 2, 3> Hp;
  Eigen::Matrix2d Hl;
  const Eigen::Vector2d predicted = predictRangeBearing(ekf.pose(), ekf.landmarkPosition(1), &Hp, &Hl);
  const DenseUpdate dense = denseUpdate(P, Hp, Hl, 5, obs.covariance);
  const Eigen::MatrixXd& P_expected = dense.P;
  Eigen::VectorXd x_expected = x + dense.K * rangeBearingInnovation(obs.range_bearing, predicted);

  ekf.update(1, obs);
  EXPECT_TRUE(ekf.covariance().isApprox(P_expected, 1e-9)) << ekf.covariance() - P_expected;
  EXPECT_TRUE(ekf.pose().vector().isApprox(x_expected.head<3>(), 1e-9));
  EXPECT_TRUE(ekf.landmarkPosition(2).isApprox(x_expected.segment<2>(7), 1e-9));
}

TEST(EkfSlam, AugmentationFollowsTheSeedsEquations) {
  EkfSlamOptions options;
  const Eigen::Matrix3d P0 = Eigen::Vector3d(0.01, 0.02, 0.005).asDiagonal();
  EkfSlam ekf(options, Pose2(1.0, 2.0, 0.5), P0);
  Observation obs;
  obs.range_bearing = {2.0, 0.3};
  obs.covariance = Eigen::Vector2d(0.01, 0.0004).asDiagonal();
  ekf.augment(obs, 4);
  Eigen::Matrix<double, 2, 3> Fp;
  Eigen::Matrix2d Fz;
  const Eigen::Vector2d m = landmarkFromRangeBearing(Pose2(1.0, 2.0, 0.5), obs.range_bearing, &Fp, &Fz);
  EXPECT_TRUE(ekf.landmarkPosition(0).isApprox(m));
  const Eigen::Matrix2d B = Fp * P0 * Fp.transpose() + Fz * obs.covariance * Fz.transpose();
  EXPECT_TRUE(ekf.landmarkCovariance(0).isApprox(B, 1e-12));
  const Eigen::Matrix<double, 2, 3> cross = ekf.covariance().block(3, 0, 2, 3);
  EXPECT_TRUE(cross.isApprox(Fp * P0, 1e-12));
  EXPECT_EQ(ekf.landmarkRecord(0).id, 4);
}

TEST(EkfSlam, PredictionTouchesOnlyThePoseBlocks) {
  EkfSlam ekf(EkfSlamOptions{}, Pose2(), smallCovariance());
  std::mt19937 rng(1);
  ekf.augment(sighting(Pose2(), {2, 0}, 0.1, 0.02, rng), 0);
  ekf.augment(sighting(Pose2(), {0, 2}, 0.1, 0.02, rng), 1);
  const Eigen::MatrixXd before = ekf.covariance();
  ekf.predict(incrementFromDelta(Pose2(0.4, 0.0, 0.2), 1.0, OdometryNoise{}));
  EXPECT_TRUE(ekf.covariance().bottomRightCorner(4, 4).isApprox(before.bottomRightCorner(4, 4)));
  EXPECT_GT(ekf.poseCovariance()(0, 0), before(0, 0));
}

// Drives a 5 m square loop among landmarks set off the path, with simulated odometry and
// sighting noise drawn from the filter's own noise model.
struct LoopResult {
  double nees_mean = 0.0;
  double final_error_m = 0.0;
  // Position variance just before and after the first sighting of landmark 0 on the way home.
  double pose_variance_before_closure = 0.0;
  double pose_variance_after_closure = 0.0;
  int landmarks = 0;
  int observations = 0;
  int rejected = 0;
};

LoopResult driveLoop(unsigned seed, AssociationMethod method, bool first_estimate_jacobians = true) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::vector<Eigen::Vector2d> landmarks = {{2.5, -1.5}, {6.5, 2.5}, {2.5, 6.5}, {-1.5, 2.5},
                                                  {6.0, -1.0}, {6.0, 6.0}, {-1.0, 6.0}, {-1.0, -1.0}};
  OdometryNoise noise;
  EkfSlamOptions options;
  options.association.method = method;
  options.lifecycle.confirm_sightings = 1;
  options.first_estimate_jacobians = first_estimate_jacobians;
  EkfSlam ekf(options, Pose2(), smallCovariance());
  Pose2 truth;
  LoopResult result;
  double nees_sum = 0.0;
  int nees_count = 0;
  const int steps = 200;
  for (int k = 0; k < steps; ++k) {
    // A square-ish loop: forward 0.1 m per step, turning at the corners.
    const double turn = (k % 50 == 49) ? kPi / 2 : 0.0;
    const Pose2 true_delta(0.1, 0.0, turn);
    truth = truth * true_delta;
    const PoseIncrement reported = incrementFromDelta(true_delta, 0.5, noise);
    const Eigen::LLT<Eigen::Matrix3d> llt(reported.covariance);
    const Eigen::Vector3d e = llt.matrixL() * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Pose2 noisy(true_delta.x() + e.x(), true_delta.y() + e.y(), true_delta.theta() + e.z());
    ekf.predict(incrementFromDelta(noisy, 0.5, noise));
    std::vector<Observation> set;
    for (std::size_t j = 0; j < landmarks.size(); ++j) {
      const Eigen::Vector2d z = predictRangeBearing(truth, landmarks[j]);
      if (z.x() < 4.0 && std::abs(z.y()) < 1.2) {
        set.push_back(sighting(truth, landmarks[j], 0.05, 0.01, rng, static_cast<int>(j)));
      }
    }
    const bool closes_loop = k > 150 && result.pose_variance_after_closure == 0.0 &&
                             std::any_of(set.begin(), set.end(), [](const Observation& o) { return o.known_id == 0; });
    const double before = ekf.poseCovariance().topLeftCorner<2, 2>().trace();
    const CorrectionReport report = ekf.correct(set, Stamp::fromSeconds(k * 0.5));
    result.observations += static_cast<int>(set.size());
    result.rejected += report.rejected;
    if (closes_loop) {
      result.pose_variance_before_closure = before;
      result.pose_variance_after_closure = ekf.poseCovariance().topLeftCorner<2, 2>().trace();
    }
    const Eigen::Vector3d err(truth.x() - ekf.pose().x(), truth.y() - ekf.pose().y(),
                              wrapAngle(truth.theta() - ekf.pose().theta()));
    nees_sum += err.dot(ekf.poseCovariance().ldlt().solve(err));
    ++nees_count;
  }
  result.nees_mean = nees_sum / nees_count;
  result.landmarks = ekf.landmarkCount();
  result.final_error_m = (truth.translation() - ekf.pose().translation()).norm();
  return result;
}

TEST(EkfSlam, ConsistentOnASimulatedLoopWithKnownIds) {
  double nees = 0.0;
  const int runs = 20;
  for (int run = 0; run < runs; ++run) nees += driveLoop(100 + run, AssociationMethod::kKnownIds).nees_mean;
  nees /= runs;
  // 3 degrees of freedom: an ideal filter averages 3. EKF SLAM is slightly optimistic.
  EXPECT_GT(nees, 1.5);
  EXPECT_LT(nees, 6.0);
}

TEST(EkfSlam, FirstEstimateJacobiansAreLessOverconfidentThanTheStandardOnes) {
  double nees_first = 0.0;
  double nees_standard = 0.0;
  const int runs = 20;
  for (int run = 0; run < runs; ++run) {
    nees_first += driveLoop(200 + run, AssociationMethod::kKnownIds, true).nees_mean / runs;
    nees_standard += driveLoop(200 + run, AssociationMethod::kKnownIds, false).nees_mean / runs;
  }
  EXPECT_LT(nees_first, nees_standard);
}

TEST(EkfSlam, FirstEstimateUpdateLinearisesAtThePredictedPoseAndTheFirstLandmarkEstimate) {
  EkfSlamOptions options;
  EkfSlam ekf(options, Pose2(0.2, -0.1, 0.3), Eigen::Vector3d(0.04, 0.03, 0.01).asDiagonal());
  std::mt19937 rng(5);
  const Pose2 truth(0.2, -0.1, 0.3);
  ekf.augment(sighting(truth, {3, 1}, 0.1, 0.02, rng), 0);
  const Eigen::Vector2d first = ekf.landmarkPosition(0);
  ekf.predict(incrementFromDelta(Pose2(0.5, 0.05, 0.1), 1.0, OdometryNoise{}));
  const Pose2 predicted = ekf.pose();
  ekf.update(0, sighting(truth * Pose2(0.5, 0.05, 0.1), {3, 1}, 0.1, 0.02, rng));
  ASSERT_GT((ekf.landmarkPosition(0) - first).norm(), 1e-4);  // the update moved both
  ASSERT_GT((ekf.pose().translation() - predicted.translation()).norm(), 1e-4);

  // A second sighting in the same set: H at (predicted pose, first estimate), nu at the current.
  const Eigen::MatrixXd P = ekf.covariance();
  const Observation obs = sighting(truth * Pose2(0.5, 0.05, 0.1), {3, 1}, 0.1, 0.02, rng);
  Eigen::Matrix<double, 2, 3> Hp;
  Eigen::Matrix2d Hl;
  predictRangeBearing(predicted, first, &Hp, &Hl);
  const DenseUpdate dense = denseUpdate(P, Hp, Hl, 3, obs.covariance);
  const Eigen::MatrixXd& P_expected = dense.P;
  const Eigen::Vector2d nu =
      rangeBearingInnovation(obs.range_bearing, predictRangeBearing(ekf.pose(), ekf.landmarkPosition(0)));
  const Eigen::Vector3d pose_expected = ekf.pose().vector() + (dense.K * nu).head<3>();
  ekf.update(0, obs);
  EXPECT_TRUE(ekf.covariance().isApprox(P_expected, 1e-9)) << ekf.covariance() - P_expected;
  EXPECT_TRUE(ekf.pose().vector().isApprox(pose_expected, 1e-9));
}

TEST(EkfSlam, JointAssociationMatchesKnownIdsOnWellSeparatedLandmarks) {
  int rejected = 0;
  int observations = 0;
  for (unsigned seed : {11u, 12u, 13u, 14u, 15u, 16u}) {
    const LoopResult known = driveLoop(seed, AssociationMethod::kKnownIds);
    const LoopResult joint = driveLoop(seed, AssociationMethod::kJoint);
    // The same map: one landmark per real one.
    EXPECT_EQ(joint.landmarks, known.landmarks) << seed;
    EXPECT_EQ(joint.landmarks, 8) << seed;
    if (seed <= 13u) {
      EXPECT_LT(joint.final_error_m, 0.5) << seed;
    }
    rejected += joint.rejected;
    observations += joint.observations;
  }
  // Few true matches lost: the gate's 1% and the odd ambiguous one (counted over all runs,
  // since one run's count of such rare events is itself noisy).
  EXPECT_LT(rejected, observations / 30);
}

TEST(EkfSlam, LoopClosureShrinksPoseCovariance) {
  for (unsigned seed : {5u, 6u, 7u}) {
    const LoopResult r = driveLoop(seed, AssociationMethod::kKnownIds);
    ASSERT_GT(r.pose_variance_after_closure, 0.0) << "the loop was never closed";
    EXPECT_LT(r.pose_variance_after_closure, 0.7 * r.pose_variance_before_closure) << seed;
  }
}

TEST(EkfSlam, KnownIdOutlierIsRejected) {
  EkfSlamOptions options;
  options.association.method = AssociationMethod::kKnownIds;
  EkfSlam ekf(options, Pose2(), smallCovariance());
  std::mt19937 rng(2);
  ekf.correct({sighting(Pose2(), {3, 0}, 0.05, 0.01, rng, 6)}, Stamp::fromSeconds(0));
  // A misread barcode: id 6 reported for something 2 m away from landmark 6.
  Observation wrong = sighting(Pose2(), {1, 1}, 0.05, 0.01, rng, 6);
  const CorrectionReport report = ekf.correct({wrong}, Stamp::fromSeconds(1));
  EXPECT_EQ(report.rejected, 1);
  EXPECT_NEAR(ekf.pose().x(), 0.0, 1e-6);
}

TEST(EkfSlam, SpuriousLandmarkSeenOnceIsDropped) {
  EkfSlamOptions options;
  options.association.method = AssociationMethod::kMahalanobis;
  options.lifecycle.confirm_sightings = 2;
  options.lifecycle.tentative_timeout_s = 5.0;
  EkfSlam ekf(options, Pose2(), smallCovariance());
  std::mt19937 rng(9);
  for (int k = 0; k < 10; ++k) {
    std::vector<Observation> set = {sighting(Pose2(), {3, 0}, 0.05, 0.01, rng)};
    if (k == 1) set.push_back(sighting(Pose2(), {0, 3}, 0.05, 0.01, rng));  // seen once
    ekf.correct(set, Stamp::fromSeconds(k));
  }
  ASSERT_EQ(ekf.landmarkCount(), 1);
  EXPECT_TRUE(ekf.landmarkRecord(0).permanent);
  EXPECT_NEAR(ekf.landmarkPosition(0).x(), 3.0, 0.1);
  EXPECT_EQ(ekf.dimension(), 5);
}

TEST(EkfSlam, HeadingMeasurementPullsTheHeading) {
  EkfSlam ekf(EkfSlamOptions{}, Pose2(0, 0, 3.1), Eigen::Vector3d(1e-4, 1e-4, 0.1).asDiagonal());
  ekf.correctHeading(-3.1, 0.01);  // across the +-pi seam
  EXPECT_NEAR(wrapAngle(ekf.pose().theta() + 3.1), 0.0, 0.01);
  EXPECT_LT(ekf.poseCovariance()(2, 2), 1e-3);
}

TEST(EkfSlam, CovarianceStaysSymmetricAndPositive) {
  EkfSlamOptions options;
  options.association.method = AssociationMethod::kKnownIds;
  EkfSlam ekf(options, Pose2(), smallCovariance());
  std::mt19937 rng(4);
  Pose2 truth;
  for (int k = 0; k < 500; ++k) {
    truth = truth * Pose2(0.05, 0.0, 0.02);
    ekf.predict(incrementFromDelta(Pose2(0.05, 0.0, 0.02), 0.1, OdometryNoise{}));
    std::vector<Observation> set;
    for (int j = 0; j < 12; ++j) {
      const Eigen::Vector2d m(3.0 * std::cos(j * 0.5), 3.0 * std::sin(j * 0.5));
      if ((m - truth.translation()).norm() < 4.0) set.push_back(sighting(truth, m, 0.05, 0.01, rng, j));
    }
    ekf.correct(set, Stamp::fromSeconds(k * 0.1));
  }
  const Eigen::MatrixXd P = ekf.covariance();
  EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(P);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12);
}

}  // namespace
}  // namespace tankside::core
