#include "tankside/core/slam/data_association.h"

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
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = AssociationOptions{};
  o.new_landmark_probability = 0.5;
  EXPECT_THROW(o.check(), std::invalid_argument);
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
  EXPECT_DOUBLE_EQ(gates.joint(100), chiSquareQuantile(0.95, 200));  // beyond the precomputed ones
  EXPECT_EQ(gates.joint(0), 0.0);
}

}  // namespace
}  // namespace tankside::core
