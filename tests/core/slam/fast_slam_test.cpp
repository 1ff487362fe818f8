#include "tankside/core/slam/fast_slam.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "simulated_sighting.h"

#include "tankside/core/model/angle.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/slam/ekf_slam.h"
#include "tankside/core/slam/fast_slam_parameters.h"
#include "tankside/core/slam/particle_landmark_index.h"
#include "tankside/core/slam/range_bearing_model.h"
#include "tankside/core/slam/slam_parameters.h"

namespace tankside::core {
namespace {

using testing::sighting;

Eigen::Matrix3d smallCovariance() { return Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal(); }

double weightSum(const FastSlam& f) {
  double sum = 0.0;
  for (const Particle& p : f.particles()) sum += std::exp(p.log_weight);
  return sum;
}

struct LoopResult {
  double nees_mean = 0.0;
  double final_error_m = 0.0;
  int landmarks = 0;
  int observations = 0;
  int rejected = 0;
  std::vector<Eigen::Vector3d> poses;  // per step, for determinism checks
  // How often each true landmark (first) was applied to each filter landmark (second).
  std::map<std::pair<int, int>, int> associations;
};

const std::vector<Eigen::Vector2d>& loopLandmarks() {
  static const std::vector<Eigen::Vector2d> landmarks = {{2.5, -1.5}, {6.5, 2.5}, {2.5, 6.5}, {-1.5, 2.5},
                                                         {6.0, -1.0}, {6.0, 6.0}, {-1.0, 6.0}, {-1.0, -1.0}};
  return landmarks;
}

// The EKF test's 5 m square loop among 8 landmarks, driven by the same simulation for either
// filter, so that their results are comparable seed for seed.
LoopResult driveLoop(SlamFilter& filter, unsigned seed, double range_sigma_m = 0.05, double bearing_sigma_rad = 0.01) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::vector<Eigen::Vector2d>& landmarks = loopLandmarks();
  const OdometryNoise noise;
  Pose2 truth;
  LoopResult result;
  double nees_sum = 0.0;
  const int steps = 200;
  for (int k = 0; k < steps; ++k) {
    const double turn = (k % 50 == 49) ? kPi / 2 : 0.0;
    const Pose2 true_delta(0.1, 0.0, turn);
    truth = truth * true_delta;
    const PoseIncrement reported = incrementFromDelta(true_delta, 0.5, noise);
    const Eigen::LLT<Eigen::Matrix3d> llt(reported.covariance);
    const Eigen::Vector3d e = llt.matrixL() * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Pose2 noisy(true_delta.x() + e.x(), true_delta.y() + e.y(), true_delta.theta() + e.z());
    filter.predict(incrementFromDelta(noisy, 0.5, noise));
    std::vector<Observation> set;
    for (std::size_t j = 0; j < landmarks.size(); ++j) {
      const Eigen::Vector2d z = predictRangeBearing(truth, landmarks[j]);
      if (z.x() < 4.0 && std::abs(z.y()) < 1.2) {
        set.push_back(sighting(truth, landmarks[j], range_sigma_m, bearing_sigma_rad, rng, static_cast<int>(j)));
      }
    }
    const CorrectionReport report = filter.correct(set, Stamp::fromSeconds(k * 0.5));
    result.observations += static_cast<int>(set.size());
    result.rejected += report.rejected;
    for (std::size_t i = 0; i < set.size() && i < report.landmark_ids.size(); ++i) {
      if (report.landmark_ids[i] >= 0) ++result.associations[{*set[i].known_id, report.landmark_ids[i]}];
    }
    const Eigen::Vector3d err(truth.x() - filter.pose().x(), truth.y() - filter.pose().y(),
                              wrapAngle(truth.theta() - filter.pose().theta()));
    nees_sum += err.dot(filter.poseCovariance().ldlt().solve(err));
    result.poses.push_back(filter.pose().vector());
  }
  result.nees_mean = nees_sum / steps;
  result.landmarks = filter.landmarkCount();
  result.final_error_m = (truth.translation() - filter.pose().translation()).norm();
  return result;
}

FastSlamOptions loopOptions(AssociationMethod method, int particles = 100) {
  FastSlamOptions options;
  options.particles = particles;
  options.association.method = method;
  options.lifecycle.confirm_sightings = 1;
  // The loop's odometry errors are Gaussian draws of the model's covariance: the matching
  // proposal is Gaussian (the heavy-tailed default is tested on its own below).
  options.motion_noise_dof = 0;
  return options;
}

// Sightings about as good as the seed's rangefinder corners. Much sharper sightings than
// odometry (the EKF test's 0.05 m, 0.01 rad) make FastSLAM 1.0's proposal, which ignores the
// sightings, waste most particles at every step; that case is left to the EKF.
constexpr double kRangeSigmaM = 0.15;
constexpr double kBearingSigmaRad = 0.03;

LoopResult fastLoop(unsigned seed, const FastSlamOptions& options) {
  FastSlam filter(options, Pose2(), smallCovariance());
  return driveLoop(filter, seed, kRangeSigmaM, kBearingSigmaRad);
}

TEST(FastSlam, ConsistentOnASimulatedLoopWithKnownIds) {
  double nees = 0.0;
  const int runs = 10;
  for (int run = 0; run < runs; ++run) {
    FastSlamOptions options = loopOptions(AssociationMethod::kKnownIds, 300);
    options.seed = 100 + static_cast<std::uint64_t>(run);
    nees += fastLoop(100 + static_cast<unsigned>(run), options).nees_mean;
  }
  nees /= runs;
  // 3 dof: an ideal filter averages 3. FastSLAM 1.0 is known to grow optimistic as
  // resampling thins out the trajectory history (Bailey, Nieto and Nebot 2006): its particle
  // spread underestimates the error over a loop, so the band is far wider on the upper side
  // than the EKF's. A broken weight or proposal lands in the hundreds or thousands.
  EXPECT_GT(nees, 1.0);
  EXPECT_LT(nees, 40.0);
}

TEST(FastSlam, HeavyTailedProposalIsAsConsistentAsTheGaussianOnGaussianOdometry) {
  // The default Student-t proposal (4 dof) against odometry that really is Gaussian, at the
  // default 1000 particles, beside the Gaussian proposal on the same runs. Both are somewhat
  // overconfident here (FastSLAM 1.0's resampling thins the cloud; mean NEES above the 3 of a
  // consistent 3-dof estimate); what the heavy tails may not do is make that clearly worse,
  // nor hide it by spreading the cloud far wider than the odometry's covariance.
  double nees_student = 0.0;
  double nees_gaussian = 0.0;
  const int runs = 4;
  for (int run = 0; run < runs; ++run) {
    FastSlamOptions options = loopOptions(AssociationMethod::kKnownIds, 1000);
    options.seed = 100 + static_cast<std::uint64_t>(run);
    nees_gaussian += fastLoop(100 + static_cast<unsigned>(run), options).nees_mean;
    options.motion_noise_dof = FastSlamOptions{}.motion_noise_dof;
    ASSERT_EQ(options.motion_noise_dof, 4);
    nees_student += fastLoop(100 + static_cast<unsigned>(run), options).nees_mean;
  }
  nees_student /= runs;
  nees_gaussian /= runs;
  EXPECT_GT(nees_gaussian, 1.5);
  EXPECT_LT(nees_gaussian, 12.0);
  EXPECT_LT(nees_student, 1.3 * nees_gaussian) << "student " << nees_student << " gaussian " << nees_gaussian;
  EXPECT_GT(nees_student, 0.7 * nees_gaussian) << "student " << nees_student << " gaussian " << nees_gaussian;
}

TEST(FastSlam, FinalErrorIsComparableToTheEkf) {
  double fast = 0.0;
  double ekf = 0.0;
  const int runs = 8;
  for (int run = 0; run < runs; ++run) {
    const auto seed = static_cast<unsigned>(200 + run);
    FastSlamOptions options = loopOptions(AssociationMethod::kKnownIds, 300);
    options.seed = seed;
    fast += fastLoop(seed, options).final_error_m;
    EkfSlamOptions ekf_options;
    ekf_options.association.method = AssociationMethod::kKnownIds;
    ekf_options.lifecycle.confirm_sightings = 1;
    EkfSlam filter(ekf_options, Pose2(), smallCovariance());
    ekf += driveLoop(filter, seed, kRangeSigmaM, kBearingSigmaRad).final_error_m;
  }
  EXPECT_LT(fast / runs, 2.0 * ekf / runs + 0.1) << "fast " << fast / runs << " ekf " << ekf / runs;
}

TEST(FastSlam, JointAssociationBuildsTheSameMapAsKnownIds) {
  for (unsigned seed : {11u, 12u, 13u}) {
    FastSlamOptions options = loopOptions(AssociationMethod::kJoint, 300);
    options.seed = seed;
    const LoopResult joint = fastLoop(seed, options);
    options.association.method = AssociationMethod::kKnownIds;
    const LoopResult known = fastLoop(seed, options);
    ASSERT_EQ(known.landmarks, 8) << seed;
    // The best particle may have missed one re-sighting at the loop closure and started a
    // duplicate; more would mean association is broken.
    EXPECT_GE(joint.landmarks, 8) << seed;
    EXPECT_LE(joint.landmarks, 9) << seed;
    EXPECT_LT(joint.rejected, joint.observations / 20) << seed;
    EXPECT_LT(joint.final_error_m, 1.0) << seed;
    // Sighting by sighting, each true landmark is applied to one filter landmark of its own
    // (a second one for the allowed duplicate, once in the run), and no filter landmark takes
    // sightings of two true ones: a merge of two landmarks, or a split of one, fails here.
    std::map<int, std::set<int>> filter_landmarks_of_true;
    std::map<int, std::set<int>> true_landmarks_of_filter;
    for (const auto& [pair, count] : joint.associations) {
      filter_landmarks_of_true[pair.first].insert(pair.second);
      true_landmarks_of_filter[pair.second].insert(pair.first);
    }
    EXPECT_EQ(filter_landmarks_of_true.size(), loopLandmarks().size()) << seed;
    int splits = 0;
    for (const auto& [truth, filter_ids] : filter_landmarks_of_true) {
      EXPECT_LE(filter_ids.size(), 2u) << seed << " true landmark " << truth;
      if (filter_ids.size() > 1) ++splits;
    }
    EXPECT_LE(splits, 1) << seed;
    EXPECT_EQ(splits, joint.landmarks - known.landmarks) << seed;
    for (const auto& [filter_id, truths] : true_landmarks_of_filter) {
      EXPECT_EQ(truths.size(), 1u) << seed << " filter landmark " << filter_id << " took sightings of "
                                   << truths.size() << " true landmarks";
    }
  }
}

TEST(FastSlam, SameSeedSameRunDifferentSeedDifferentRun) {
  FastSlamOptions options = loopOptions(AssociationMethod::kJoint, 50);
  options.seed = 5;
  const LoopResult a = fastLoop(1, options);
  const LoopResult b = fastLoop(1, options);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t k = 0; k < a.poses.size(); ++k) ASSERT_EQ(a.poses[k], b.poses[k]) << k;
  options.seed = 6;
  const LoopResult c = fastLoop(1, options);
  EXPECT_NE(a.poses.back(), c.poses.back());
}

TEST(FastSlam, IdenticalResultsWithOneAndSeveralThreads) {
  for (const AssociationMethod method : {AssociationMethod::kJoint, AssociationMethod::kKnownIds}) {
    FastSlamOptions options = loopOptions(method, 300);
    options.seed = 9;
    options.threads = 1;
    FastSlam one(options, Pose2(), smallCovariance());
    const LoopResult a = driveLoop(one, 3);
    options.threads = 4;
    FastSlam four(options, Pose2(), smallCovariance());
    const LoopResult b = driveLoop(four, 3);
    for (std::size_t k = 0; k < a.poses.size(); ++k) ASSERT_EQ(a.poses[k], b.poses[k]) << k;
    ASSERT_EQ(one.particles().size(), four.particles().size());
    for (std::size_t p = 0; p < one.particles().size(); ++p) {
      EXPECT_EQ(one.particles()[p].log_weight, four.particles()[p].log_weight);
      EXPECT_EQ(one.particles()[p].world_from_body.vector(), four.particles()[p].world_from_body.vector());
    }
    EXPECT_EQ(one.resamplings(), four.resamplings());
    EXPECT_GT(one.resamplings(), 0u);
  }
}

TEST(FastSlam, MotionBetweenMeasurementsIsSampledOnceWithTheComposedSpread) {
  FastSlamOptions options;
  options.particles = 4000;
  FastSlam filter(options, Pose2(1.0, 2.0, 0.3), Eigen::Matrix3d::Zero());
  // 50 small straight steps: little heading noise piles up, so nothing is sampled yet.
  OdometryNoise noise;
  noise.rotation_per_sqrt_m = 0.01;
  noise.rotation_per_sqrt_s = 0.001;
  const PoseIncrement step = incrementFromDelta(Pose2(0.02, 0.0, 0.0), 0.02, noise);
  Pose2 expected_mean(1.0, 2.0, 0.3);
  for (int k = 0; k < 50; ++k) {
    filter.predict(step);
    expected_mean = expected_mean * step.delta;
  }
  for (const Particle& p : filter.particles()) ASSERT_EQ(p.world_from_body.vector(), Pose2(1.0, 2.0, 0.3).vector());
  EXPECT_TRUE(filter.pose().vector().isApprox(expected_mean.vector(), 1e-12));  // the summary moved
  const Eigen::Matrix3d predicted_covariance = filter.poseCovariance();
  filter.applyPendingMotion();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Particle& p : filter.particles()) mean += p.world_from_body.translation() / options.particles;
  EXPECT_NEAR((mean - expected_mean.translation()).norm(), 0.0, 0.01);
  // The sampled spread is the first-order composed one (within sampling error, ~2% at 4000).
  const Eigen::Matrix3d sampled = filter.poseCovariance();
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(sampled(d, d) / predicted_covariance(d, d), 1.0, 0.1) << d;
}

// Per axis, for the particles moved once by `increment` from the origin: the sample variance
// over the model's, the fraction beyond 3 model sigmas and the median |deviation| in sigmas.
struct SampledShape {
  Eigen::Vector3d variance_ratio = Eigen::Vector3d::Zero();
  Eigen::Vector3d beyond_3_sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d median_abs_sigma = Eigen::Vector3d::Zero();
};

SampledShape sampleOnce(int motion_noise_dof, const PoseIncrement& increment) {
  FastSlamOptions options;
  options.particles = 20000;
  options.motion_noise_dof = motion_noise_dof;
  FastSlam filter(options, Pose2(), Eigen::Matrix3d::Zero());
  filter.predict(increment);
  filter.applyPendingMotion();
  SampledShape shape;
  for (int d = 0; d < 3; ++d) {
    const double sigma = std::sqrt(increment.covariance(d, d));
    std::vector<double> deviation;
    double sum_squares = 0.0;
    for (const Particle& p : filter.particles()) {
      // From the origin, world_from_body is the sampled increment itself.
      const double e = (p.world_from_body.vector() - increment.delta.vector())(d) / sigma;
      deviation.push_back(std::abs(e));
      sum_squares += e * e;
    }
    const auto n = static_cast<double>(deviation.size());
    shape.variance_ratio(d) = sum_squares / n;
    shape.beyond_3_sigma(d) = static_cast<double>(std::count_if(deviation.begin(), deviation.end(),
                                                                [](double e) { return e > 3.0; })) / n;
    std::nth_element(deviation.begin(), deviation.begin() + static_cast<std::ptrdiff_t>(deviation.size() / 2),
                     deviation.end());
    shape.median_abs_sigma(d) = deviation[deviation.size() / 2];
  }
  return shape;
}

TEST(FastSlam, StudentNoiseKeepsTheModelCovarianceWithHeavierTails) {
  PoseIncrement increment;
  increment.delta = Pose2(0.3, 0.0, 0.1);
  increment.covariance = Eigen::Vector3d(4e-4, 1e-4, 9e-4).asDiagonal();  // heading sigma 0.03 rad: sampled at once

  const SampledShape gaussian = sampleOnce(0, increment);
  const SampledShape student = sampleOnce(3, increment);
  for (int d = 0; d < 3; ++d) {
    // Gaussian: 0.27 % beyond 3 sigma, median |e| 0.674 sigma.
    EXPECT_NEAR(gaussian.variance_ratio(d), 1.0, 0.05) << d;
    EXPECT_NEAR(gaussian.beyond_3_sigma(d), 0.0027, 0.0015) << d;
    EXPECT_NEAR(gaussian.median_abs_sigma(d), 0.674, 0.03) << d;
    // Student-t, 3 dof, unit variance: t / sqrt(3), 1.4 % beyond 3 sigma (|t| > 5.2), median
    // |e| 0.765 / sqrt(3) = 0.442 sigma. Its sample variance converges slowly (no fourth
    // moment), hence the wider band.
    EXPECT_NEAR(student.variance_ratio(d), 1.0, 0.25) << d;
    EXPECT_NEAR(student.beyond_3_sigma(d), 0.014, 0.004) << d;
    EXPECT_NEAR(student.median_abs_sigma(d), 0.442, 0.03) << d;
  }
}

TEST(FastSlam, PendingHeadingUncertaintyIsSampledBeforeItOutgrowsTheLinearisation) {
  FastSlamOptions options;
  options.particles = 100;
  FastSlam filter(options, Pose2(), Eigen::Matrix3d::Zero());
  PoseIncrement turn;
  turn.delta = Pose2(0.1, 0.0, 0.2);
  turn.covariance = Eigen::Vector3d(1e-4, 1e-4, 0.03 * 0.03).asDiagonal();
  filter.predict(turn);  // sigma 0.03 rad: pending
  EXPECT_EQ(filter.particles()[0].world_from_body.vector(), Pose2().vector());
  filter.predict(turn);  // sigma 0.042 rad: still pending
  EXPECT_EQ(filter.particles()[0].world_from_body.vector(), Pose2().vector());
  filter.predict(turn);  // sigma 0.052 rad > 0.05: sampled
  EXPECT_NEAR(filter.particles()[0].world_from_body.theta(), 0.6, 0.3);
  EXPECT_NE(filter.particles()[0].world_from_body.vector(), Pose2().vector());
}

TEST(ParticleLandmarkIndex, RefreshingSeveralSlotsAtOnceEqualsOneByOne) {
  std::vector<Particle> particles(6);
  for (std::size_t p = 0; p < particles.size(); ++p) {
    for (const int slot : {1, 4, 9, 30}) {
      if ((slot + static_cast<int>(p)) % 3 == 0) continue;  // not every particle holds every slot
      ParticleLandmark l;
      l.mean_m = Eigen::Vector2d(slot + 0.1 * static_cast<double>(p), -0.2 * static_cast<double>(p));
      l.covariance_m2 = Eigen::Vector2d(0.01 * (1 + p), 0.02).asDiagonal();
      particles[p].landmarks.set(slot, l);
    }
  }
  ParticleLandmarkIndex one_by_one;
  ParticleLandmarkIndex at_once;
  for (const int slot : {1, 4, 9, 30}) one_by_one.refresh(slot, particles);
  at_once.refresh(std::vector<int>{1, 4, 9, 30}, particles);
  ASSERT_EQ(at_once.slotCount(), one_by_one.slotCount());
  for (int slot = 0; slot < at_once.slotCount(); ++slot) EXPECT_EQ(at_once.holders(slot), one_by_one.holders(slot));
  EXPECT_GT(at_once.holders(4), 0);
  for (const double x : {1.0, 4.2, 9.0, 30.1}) {
    Eigen::AlignedBox2d seen(Eigen::Vector2d(x, -0.5), Eigen::Vector2d(x + 0.1, 0.0));
    EXPECT_EQ(at_once.near(seen, 3.0, 0.01, 0.0), one_by_one.near(seen, 3.0, 0.01, 0.0)) << x;
    EXPECT_FALSE(at_once.near(seen, 3.0, 0.01, 0.0).empty()) << x;
  }
}

TEST(FastSlam, TwoSightingsOfOneLandmarkInASetActLikeTwoSetsInARow) {
  FastSlamOptions options = loopOptions(AssociationMethod::kKnownIds, 50);
  FastSlam together(options, Pose2(), Eigen::Vector3d(1e-3, 1e-3, 1e-4).asDiagonal());
  FastSlam apart(options, Pose2(), Eigen::Vector3d(1e-3, 1e-3, 1e-4).asDiagonal());
  std::mt19937 rng(21);
  const Observation first = sighting(Pose2(), {2.0, 1.0}, 0.05, 0.01, rng, 7);
  const Observation second = sighting(Pose2(), {2.0, 1.0}, 0.05, 0.01, rng, 7);
  const Observation third = sighting(Pose2(), {2.0, 1.0}, 0.05, 0.01, rng, 7);
  together.correct({first}, Stamp::fromSeconds(0));
  apart.correct({first}, Stamp::fromSeconds(0));
  together.correct({second, third}, Stamp::fromSeconds(1));
  apart.correct({second}, Stamp::fromSeconds(1));
  apart.correct({third}, Stamp::fromSeconds(1));
  for (std::size_t p = 0; p < together.particles().size(); ++p) {
    const ParticleLandmark* a = together.particles()[p].landmarks.find(0);
    const ParticleLandmark* b = apart.particles()[p].landmarks.find(0);
    ASSERT_NE(a, nullptr);
    ASSERT_NE(b, nullptr);
    EXPECT_TRUE(a->mean_m.isApprox(b->mean_m, 1e-12)) << p;
    EXPECT_TRUE(a->covariance_m2.isApprox(b->covariance_m2, 1e-12)) << p;
    EXPECT_EQ(a->record.sightings, 3);
  }
}

TEST(FastSlam, KnownIdOutlierIsRejected) {
  FastSlamOptions options;
  options.association.method = AssociationMethod::kKnownIds;
  FastSlam filter(options, Pose2(), smallCovariance());
  std::mt19937 rng(2);
  filter.correct({sighting(Pose2(), {3, 0}, 0.05, 0.01, rng, 6)}, Stamp::fromSeconds(0));
  ASSERT_EQ(filter.landmarkCount(), 1);
  // A misread barcode: id 6 reported for something 2 m away from landmark 6.
  const CorrectionReport report = filter.correct({sighting(Pose2(), {1, 1}, 0.05, 0.01, rng, 6)}, Stamp::fromSeconds(1));
  EXPECT_EQ(report.rejected, 1);
  EXPECT_EQ(report.updated, 0);
  for (const Particle& p : filter.particles()) {
    EXPECT_EQ(p.landmarks.find(0)->record.sightings, 1);
    EXPECT_NEAR(p.landmarks.find(0)->mean_m.x(), 3.0, 0.2);
  }
  EXPECT_NEAR(filter.pose().x(), 0.0, 0.01);
}

TEST(FastSlam, WeightsStayNormalisedAndTheSnapshotShowsThem) {
  FastSlamOptions options = loopOptions(AssociationMethod::kJoint, 64);
  options.resample_threshold = 0.0;  // never resample: the weights keep their spread
  FastSlam filter(options, Pose2(), Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  std::mt19937 rng(4);
  for (int k = 0; k < 5; ++k) {
    filter.predict(incrementFromDelta(Pose2(0.1, 0.0, 0.0), 0.5, OdometryNoise{}));
    filter.correct({sighting(Pose2(0.1 * (k + 1), 0, 0), {3, 1}, 0.05, 0.01, rng)}, Stamp::fromSeconds(k));
    EXPECT_NEAR(weightSum(filter), 1.0, 1e-12);
  }
  EXPECT_EQ(filter.resamplings(), 0u);
  EXPECT_LT(filter.effectiveSampleSize(), 64.0);
  EXPECT_GT(filter.effectiveSampleSize(), 1.0);
  Snapshot snapshot;
  filter.fillSnapshot(snapshot);
  EXPECT_EQ(snapshot.filter, "fastslam");
  ASSERT_EQ(snapshot.particles.size(), 64u);
  double sum = 0.0;
  double best = 0.0;
  for (const ParticleState& p : snapshot.particles) {
    sum += p.weight;
    best = std::max(best, p.weight);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(snapshot.particles[static_cast<std::size_t>(filter.bestParticle())].weight, best);
  EXPECT_EQ(snapshot.diagnostics.effective_sample_size, filter.effectiveSampleSize());
  ASSERT_EQ(snapshot.landmarks.size(), 1u);
  EXPECT_NEAR(snapshot.landmarks[0].position_m.x(), 3.0, 0.2);
  EXPECT_EQ(snapshot.landmarks[0].sightings, 5);
}

TEST(FastSlam, ResamplesOnlyWhenTheEffectiveSampleSizeIsLow) {
  for (const double threshold : {0.0, 0.5, 1.0}) {
    FastSlamOptions options;
    options.particles = 100;
    options.resample_threshold = threshold;
    FastSlam filter(options, Pose2(), Eigen::Vector3d(1e-4, 1e-4, 0.01).asDiagonal());
    filter.correctHeading(0.0, 0.2);  // a weak compass: ESS stays near N
    const double ess = filter.effectiveSampleSize();
    EXPECT_GT(ess, 90.0);
    EXPECT_EQ(filter.resamplings(), threshold == 1.0 ? 1u : 0u) << threshold;
    filter.correctHeading(0.0, 0.01);  // a sharp one: ESS drops well below N/2
    EXPECT_LT(filter.effectiveSampleSize(), 50.0);
    EXPECT_EQ(filter.resamplings(), threshold == 0.0 ? 0u : (threshold == 1.0 ? 2u : 1u)) << threshold;
  }
}

TEST(FastSlam, ResampledParticlesShareTheirMaps) {
  FastSlamOptions options = loopOptions(AssociationMethod::kKnownIds, 50);
  FastSlam filter(options, Pose2(), Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  std::mt19937 rng(8);
  std::vector<Observation> set;
  for (int j = 0; j < 20; ++j) set.push_back(sighting(Pose2(), {2.0 + 0.2 * j, -2.0 + 0.2 * j}, 0.05, 0.01, rng, j));
  filter.correct(set, Stamp::fromSeconds(0));
  // After a move, the particles' sampled poses explain the sightings differently.
  filter.predict(incrementFromDelta(Pose2(0.5, 0.0, 0.2), 1.0, OdometryNoise{}));
  set.clear();
  for (int j = 0; j < 20; ++j) set.push_back(sighting(Pose2(0.5, 0.0, 0.2), {2.0 + 0.2 * j, -2.0 + 0.2 * j}, 0.05, 0.01, rng, j));
  filter.correct(set, Stamp::fromSeconds(1));
  filter.resample();
  int shared = 0;
  const auto& particles = filter.particles();
  for (std::size_t p = 1; p < particles.size(); ++p) {
    if (particles[p].landmarks.sharesRootWith(particles[p - 1].landmarks)) ++shared;
    EXPECT_EQ(particles[p].landmarks.size(), 20);
  }
  EXPECT_GT(shared, 0) << filter.effectiveSampleSize() << " " << filter.resamplings();  // copies of one ancestor hold one tree
  EXPECT_NEAR(weightSum(filter), 1.0, 1e-12);
}

TEST(FastSlam, DegenerateWeightsGiveUniformWeightsNotNaN) {
  FastSlamOptions options;
  options.particles = 20;
  FastSlam filter(options, Pose2(), Eigen::Vector3d(1e-4, 1e-4, 0.01).asDiagonal());
  // So sharp a compass that every particle's log likelihood is -inf.
  filter.correctHeading(1.0, 1e-300);
  EXPECT_TRUE(filter.pose().vector().allFinite());
  EXPECT_TRUE(filter.poseCovariance().allFinite());
  for (const Particle& p : filter.particles()) EXPECT_NEAR(p.log_weight, std::log(1.0 / 20), 1e-12);
  EXPECT_NEAR(filter.effectiveSampleSize(), 20.0, 1e-9);
}

TEST(FastSlam, HeadingMeasurementPullsTheHeadingWithoutCollapsingTheSet) {
  FastSlamOptions options;
  options.particles = 200;
  FastSlam filter(options, Pose2(0, 0, 3.1), Eigen::Vector3d(1e-4, 1e-4, 0.01).asDiagonal());
  filter.correctHeading(-3.12, 0.05);  // across the +-pi seam
  EXPECT_NEAR(wrapAngle(filter.pose().theta() + 3.12), 0.0, 0.05);
  EXPECT_LT(filter.poseCovariance()(2, 2), 0.01);
  // As likely a heading as the prior: most particles keep a useful weight.
  EXPECT_GT(filter.effectiveSampleSize(), 100.0);
  EXPECT_EQ(filter.resamplings(), 0u);
}

TEST(FastSlam, SpuriousLandmarkSeenOnceIsDroppedInEveryParticle) {
  FastSlamOptions options;
  options.particles = 30;
  options.association.method = AssociationMethod::kMahalanobis;
  options.lifecycle.confirm_sightings = 2;
  options.lifecycle.tentative_timeout_s = 5.0;
  FastSlam filter(options, Pose2(), smallCovariance());
  std::mt19937 rng(9);
  for (int k = 0; k < 10; ++k) {
    std::vector<Observation> set = {sighting(Pose2(), {3, 0}, 0.05, 0.01, rng)};
    if (k == 1) set.push_back(sighting(Pose2(), {0, 3}, 0.05, 0.01, rng));  // seen once
    filter.correct(set, Stamp::fromSeconds(k));
  }
  for (const Particle& p : filter.particles()) {
    ASSERT_EQ(p.landmarks.size(), 1);
    EXPECT_TRUE(p.tentative_slots.empty());
  }
  Snapshot snapshot;
  filter.fillSnapshot(snapshot);
  ASSERT_EQ(snapshot.landmarks.size(), 1u);
  EXPECT_TRUE(snapshot.landmarks[0].permanent);
  EXPECT_NEAR(snapshot.landmarks[0].position_m.x(), 3.0, 0.1);
}

TEST(FastSlam, UnmatchedSightingsAreNotFree) {
  // Two particles' worth of evidence: one that explains a sighting with its landmark, one that
  // has to call it new. The first must come out ahead.
  FastSlamOptions options;
  options.particles = 2;
  options.resample_threshold = 0.0;
  options.association.method = AssociationMethod::kMahalanobis;
  FastSlam filter(options, Pose2(), smallCovariance());
  std::mt19937 rng(3);
  filter.correct({sighting(Pose2(), {3, 0}, 0.05, 0.01, rng)}, Stamp::fromSeconds(0));
  const CorrectionReport report = filter.correct({sighting(Pose2(), {3, 0}, 0.05, 0.01, rng)}, Stamp::fromSeconds(1));
  EXPECT_EQ(report.updated, 1);
  // Both matched; now a sighting nobody can match: both pay the same, the weights stay equal.
  const double before = filter.particles()[0].log_weight - filter.particles()[1].log_weight;
  filter.correct({sighting(Pose2(), {0, 3}, 0.05, 0.01, rng)}, Stamp::fromSeconds(2));
  const double after = filter.particles()[0].log_weight - filter.particles()[1].log_weight;
  EXPECT_NEAR(after, before, 1e-9);
}

TEST(FastSlam, OptionsComeFromTheRegistryAndAreChecked) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  EXPECT_TRUE(registry.contains("fastslam.particles"));
  registry.setFromText("fastslam.particles", "250");
  registry.setFromText("fastslam.seed", "77");
  registry.setFromText("fastslam.association", "mahalanobis");
  const SlamRunOptions run = slamRunOptionsFrom(registry);
  EXPECT_EQ(run.fastslam.particles, 250);
  EXPECT_EQ(run.fastslam.seed, 77u);
  EXPECT_EQ(run.fastslam.association.method, AssociationMethod::kMahalanobis);
  EXPECT_EQ(fastSlamOptionsFrom(registry).particles, 250);

  FastSlamOptions bad;
  bad.particles = 0;
  try {
    bad.check();
    FAIL() << "particles = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fastslam.particles: 0 is below the minimum 1"), std::string::npos) << e.what();
  }
  bad = FastSlamOptions{};
  bad.resample_threshold = 1.5;
  EXPECT_THROW(bad.check(), std::invalid_argument);
  bad = FastSlamOptions{};
  bad.threads = 0;
  EXPECT_THROW(bad.check(), std::invalid_argument);
  bad = FastSlamOptions{};
  bad.motion_noise_dof = 2;  // a Student-t with 2 dof has no covariance to match
  EXPECT_THROW(bad.check(), std::invalid_argument);

  registry.setFromText("fastslam.motion_noise_dof", "4");
  EXPECT_EQ(fastSlamOptionsFrom(registry).motion_noise_dof, 4);
  EXPECT_EQ(FastSlamOptions{}.motion_noise_dof, 4);
}

}  // namespace
}  // namespace tankside::core
