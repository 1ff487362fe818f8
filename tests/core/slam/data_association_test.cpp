#include "tankside/core/slam/data_association.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

namespace tankside::core {
namespace {

// Landmarks with independent known innovations; S the same for all pairs.
class FakeModel : public AssociationModel {
 public:
  std::vector<Eigen::Vector2d> landmarks;  // world positions
  double sigma = 0.1;

  int landmarkCount() const override { return static_cast<int>(landmarks.size()); }
  int slotOfId(int id) const override { return id < landmarkCount() ? id : -1; }
  void innovation(const Observation& obs, int slot, Eigen::Vector2d* nu, Eigen::Matrix2d* S) const override {
    *nu = obs.range_bearing - landmarks[static_cast<std::size_t>(slot)];
    *S = Eigen::Matrix2d::Identity() * sigma * sigma;
  }
  Eigen::Vector2d observedPosition(const Observation& obs) const override { return obs.range_bearing; }
  Eigen::Vector2d landmarkPosition(int slot) const override { return landmarks[static_cast<std::size_t>(slot)]; }
  Eigen::MatrixXd jointInnovationCovariance(const std::vector<Observation>&,
                                            const std::vector<std::pair<int, int>>& pairs) const override {
    return Eigen::MatrixXd::Identity(2 * static_cast<Eigen::Index>(pairs.size()), 2 * static_cast<Eigen::Index>(pairs.size())) *
           sigma * sigma;
  }
};

Observation at(double x, double y, std::optional<int> id = std::nullopt) {
  Observation o;
  o.range_bearing = {x, y};  // FakeModel treats it as a world position
  o.known_id = id;
  return o;
}

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(chiSquareQuantile(0.95, 1), 3.841, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.99, 2), 9.210, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 3), 7.815, 0.08);  // Wilson-Hilferty
  EXPECT_NEAR(chiSquareQuantile(0.99, 6), 16.812, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 10), 18.307, 1e-3);
}

TEST(DataAssociation, MahalanobisGateAndNewLandmarks) {
  FakeModel model;
  model.landmarks = {{0, 0}, {5, 0}};
  AssociationOptions options;
  options.method = AssociationMethod::kMahalanobis;
  const auto r = associate(model, {at(0.05, 0.0), at(5.0, 0.1), at(20.0, 20.0), at(0.0, 0.4)}, options);
  EXPECT_EQ(r, (std::vector<int>{0, 1, kNewLandmark, kRejected}));
}

TEST(DataAssociation, TwoObservationsCannotShareALandmark) {
  FakeModel model;
  model.landmarks = {{0, 0}};
  AssociationOptions options;
  options.method = AssociationMethod::kMahalanobis;
  const auto r = associate(model, {at(0.1, 0.0), at(0.02, 0.0)}, options);
  EXPECT_EQ(r, (std::vector<int>{kRejected, 0}));
  options.method = AssociationMethod::kJoint;
  const auto j = associate(model, {at(0.1, 0.0), at(0.02, 0.0)}, options);
  EXPECT_EQ(std::count(j.begin(), j.end(), 0), 1);
}

TEST(DataAssociation, JointCompatibilityPrefersTheConsistentHypothesis) {
  // Two landmarks 0.3 m apart, two observations each individually compatible with both.
  FakeModel model;
  model.sigma = 0.2;
  model.landmarks = {{0, 0}, {0.3, 0}};
  AssociationOptions options;
  options.method = AssociationMethod::kJoint;
  const auto r = associate(model, {at(0.28, 0.0), at(0.02, 0.0)}, options);
  EXPECT_EQ(r, (std::vector<int>{1, 0}));
}

TEST(DataAssociation, SeedsNearestRuleUsesDistance) {
  FakeModel model;
  model.landmarks = {{0, 0}, {2, 0}};
  AssociationOptions options;
  options.method = AssociationMethod::kNearest;
  options.gate_m = 0.5;
  EXPECT_EQ(associate(model, {at(1.7, 0.0), at(1.0, 0.0)}, options), (std::vector<int>{1, kNewLandmark}));
}

TEST(DataAssociation, KnownIdsAreGated) {
  FakeModel model;
  model.landmarks = {{0, 0}, {5, 0}};
  AssociationOptions options;
  options.method = AssociationMethod::kKnownIds;
  const auto r = associate(model, {at(0.05, 0, 0), at(0.0, 0.0, 1), at(9, 9, 7), at(1, 1)}, options);
  EXPECT_EQ(r, (std::vector<int>{0, kRejected, kNewLandmark, kRejected}));
}

TEST(DataAssociation, OptionsAreChecked) {
  AssociationOptions o;
  o.gate_probability = 1.0;
  EXPECT_THROW(o.check("ekf"), std::invalid_argument);
  o = AssociationOptions{};
  o.new_landmark_probability = 0.5;
  EXPECT_THROW(o.check("fastslam"), std::invalid_argument);
  EXPECT_THROW(associationMethodFromName("psychic"), std::invalid_argument);
}

// The same landmarks, declaring them independent (the particle case), with optional pairs
// ruled out by a spatial index.
class IndependentFakeModel : public FakeModel {
 public:
  std::vector<std::pair<std::size_t, int>> excluded;  // (observation, slot)
  bool landmarksIndependent() const override { return true; }
  bool canMatch(std::size_t observation, int slot) const override {
    for (const auto& e : excluded) {
      if (e.first == observation && e.second == slot) return false;
    }
    return true;
  }
};

TEST(DataAssociation, IndependentLandmarksGiveTheJointDecisionsOfTheFullCovariance) {
  FakeModel full;
  IndependentFakeModel independent;
  full.landmarks = {{0, 0}, {0.3, 0}, {2, 2}, {2.25, 2}, {5, 5}};
  independent.landmarks = full.landmarks;
  AssociationOptions options;
  options.method = AssociationMethod::kJoint;
  const AssociationGates gates(options);
  // Sets with ambiguous pairs, a shared nearest landmark, an outlier and a new one.
  const std::vector<std::vector<Observation>> sets = {
      {at(0.1, 0.0), at(0.2, 0.0), at(2.1, 2.0), at(9, 9)},
      {at(0.15, 0.0), at(2.12, 2.0), at(2.2, 2.0), at(5.05, 5.0), at(0.0, 0.33)},
      {at(0.0, 0.0)}};
  for (const auto& set : sets) {
    EXPECT_EQ(associate(independent, set, options, gates), associate(full, set, options, gates));
  }
  // A pair the index rules out is not offered: the observation goes to the other candidate.
  independent.excluded = {{0, 0}};
  const auto r = associate(independent, {at(0.1, 0.0)}, options, gates);
  EXPECT_EQ(r, (std::vector<int>{1}));
}

TEST(DataAssociation, GatesAreTheChiSquareQuantilesOfTheOptions) {
  AssociationOptions options;
  options.gate_probability = 0.95;
  options.new_landmark_probability = 0.999;
  options.known_id_gate_probability = 0.9999;
  const AssociationGates gates(options);
  EXPECT_DOUBLE_EQ(gates.match(), chiSquareQuantile(0.95, 2));
  EXPECT_DOUBLE_EQ(gates.newLandmark(), chiSquareQuantile(0.999, 2));
  EXPECT_DOUBLE_EQ(gates.knownId(), chiSquareQuantile(0.9999, 2));
  EXPECT_DOUBLE_EQ(gates.joint(3), chiSquareQuantile(0.95, 6));
  // Beyond the precomputed ones: Wilson-Hilferty, within 1e-4 of the quantile at 200 dof.
  EXPECT_NEAR(gates.joint(100) / chiSquareQuantile(0.95, 200), 1.0, 1e-4);
  EXPECT_EQ(gates.joint(0), 0.0);
}

}  // namespace
}  // namespace tankside::core

namespace tankside::core {
namespace {

// Landmarks whose innovations are correlated, as an EKF's are through the shared pose: every
// pair of pairings has a cross-covariance rho * I. Cross-covariances come from the default
// innovationCrossCovariance (the off-diagonal block of jointInnovationCovariance).
class CorrelatedFakeModel : public FakeModel {
 public:
  double rho = 0.004;  // against sigma^2 = 0.01
  Eigen::MatrixXd jointInnovationCovariance(const std::vector<Observation>&,
                                            const std::vector<std::pair<int, int>>& pairs) const override {
    const auto k = static_cast<Eigen::Index>(pairs.size());
    Eigen::MatrixXd S(2 * k, 2 * k);
    for (Eigen::Index a = 0; a < k; ++a) {
      for (Eigen::Index b = 0; b < k; ++b) {
        S.block<2, 2>(2 * a, 2 * b) = Eigen::Matrix2d::Identity() * (a == b ? sigma * sigma : rho);
      }
    }
    return S;
  }
};

double directJointNis(const AssociationModel& model, const std::vector<Observation>& set, const std::vector<int>& r) {
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i] >= 0) pairs.emplace_back(static_cast<int>(i), r[i]);
  }
  const Eigen::MatrixXd S = model.jointInnovationCovariance(set, pairs);
  Eigen::VectorXd nu(S.rows());
  for (std::size_t a = 0; a < pairs.size(); ++a) {
    Eigen::Vector2d v;
    Eigen::Matrix2d s;
    model.innovation(set[static_cast<std::size_t>(pairs[a].first)], pairs[a].second, &v, &s);
    nu.segment<2>(2 * static_cast<Eigen::Index>(a)) = v;
  }
  return nu.dot(S.ldlt().solve(nu));
}

TEST(JointAssociation, IncrementalJointNisEqualsTheDirectOne) {
  CorrelatedFakeModel model;
  model.landmarks = {{0, 0}, {1, 0}, {2, 0}, {3, 0.5}, {7, 7}};
  AssociationOptions options;
  const std::vector<Observation> set = {at(0.05, 0.02), at(1.03, -0.04), at(2.0, 0.06), at(3.02, 0.47), at(20, 20)};
  AssociationStats stats;
  const auto r = associate(model, set, options, AssociationGates(options), &stats);
  EXPECT_EQ(r, (std::vector<int>{0, 1, 2, 3, kNewLandmark}));
  EXPECT_EQ(stats.nis_dof, 8);
  EXPECT_NEAR(stats.nis, directJointNis(model, set, r), 1e-9);
  EXPECT_FALSE(stats.budget_exhausted);
  EXPECT_LT(stats.search_nodes, 50);
}

TEST(JointAssociation, CorrelationsDecideWhatIndependentGatesWouldAccept) {
  // Two sightings displaced the same way are jointly likely when their innovations are
  // positively correlated (a shared pose error), and less so when not: the joint NIS of the
  // correlated model is the smaller one.
  CorrelatedFakeModel correlated;
  correlated.rho = 0.008;
  FakeModel plain;
  correlated.landmarks = plain.landmarks = {{0, 0}, {1, 0}};
  const std::vector<Observation> set = {at(0.2, 0.0), at(1.2, 0.0)};
  AssociationOptions options;
  AssociationStats a;
  AssociationStats b;
  EXPECT_EQ(associate(correlated, set, options, AssociationGates(options), &a), (std::vector<int>{0, 1}));
  EXPECT_EQ(associate(plain, set, options, AssociationGates(options), &b), (std::vector<int>{0, 1}));
  EXPECT_NEAR(b.nis, 8.0, 1e-9);                 // 4 + 4
  EXPECT_NEAR(a.nis, 8.0 / (1.0 + 0.8), 1e-6);  // the shared displacement explains most of it
}

// Landmarks crowded within 30 cm and all seen together: every sighting fits every landmark,
// and the hypotheses number n!. The search stops at its node budget and keeps only pairings
// that admit no alternative; the crowded sightings are rejected, not guessed.
TEST(JointAssociation, ACrowdedClusterStopsAtTheNodeBudgetAndGuessesNothing) {
  for (const bool independent : {false, true}) {
    IndependentFakeModel independent_model;
    CorrelatedFakeModel correlated_model;
    FakeModel& model = independent ? static_cast<FakeModel&>(independent_model) : correlated_model;
    model.sigma = 0.3;
    std::vector<Observation> set;
    for (int j = 0; j < 12; ++j) {
      const Eigen::Vector2d p(0.025 * j, 0.01 * (j % 3));
      model.landmarks.push_back(p);
      set.push_back(at(p.x() + 0.01, p.y() - 0.01));
    }
    // One landmark far from the cluster, seen too: unambiguous.
    model.landmarks.emplace_back(10.0, 10.0);
    set.push_back(at(10.02, 9.98));
    AssociationOptions options;
    options.max_search_nodes = 2000;
    AssociationStats stats;
    const auto r = associate(model, set, options, AssociationGates(options), &stats);
    EXPECT_TRUE(stats.budget_exhausted) << independent;
    EXPECT_LE(stats.search_nodes, options.max_search_nodes + 1);
    for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(r[i], kRejected) << i;
    EXPECT_EQ(r[12], 12);
    EXPECT_EQ(stats.nis_dof, 2);
  }
}

TEST(JointAssociation, ASmallClusterIsSearchedToTheEnd) {
  // Three crowded landmarks: 3! hypotheses, well within the budget; the best is found.
  FakeModel model;
  model.sigma = 0.1;
  model.landmarks = {{0, 0}, {0.1, 0}, {0.2, 0}};
  AssociationOptions options;
  AssociationStats stats;
  const auto r = associate(model, {at(0.19, 0.0), at(0.01, 0.0), at(0.11, 0.0)}, options,
                           AssociationGates(options), &stats);
  EXPECT_FALSE(stats.budget_exhausted);
  EXPECT_EQ(r, (std::vector<int>{2, 0, 1}));
}

TEST(JointAssociation, GatesOfLargeSetsFollowTheChiSquareQuantile) {
  AssociationOptions options;
  const AssociationGates gates(options);
  for (const int k : {1, 10, 64, 65, 100, 500}) {
    EXPECT_NEAR(gates.joint(k) / chiSquareQuantile(options.gate_probability, 2 * k), 1.0, 2e-3) << k;
  }
}

TEST(JointAssociation, TheBudgetMustBePositive) {
  AssociationOptions o;
  o.max_search_nodes = 0;
  EXPECT_THROW(o.check("ekf"), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
