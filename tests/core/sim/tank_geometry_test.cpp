#include "tankside/core/sim/tank_geometry.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim_test_scenarios.h"
#include "tankside/core/model/angle.h"

namespace tankside::core {
namespace {

TEST(TankGeometry, RayHitsTheNearestWallAtTheRightDistance) {
  Scenario s = test::boxScenario(4.0, 3.0, Pose2(1.0, 1.0, 0.0));
  s.pillars_m.push_back({{2.0, 0.8}, {2.4, 0.8}, {2.4, 1.2}, {2.0, 1.2}});
  const TankGeometry tank(s);
  const auto pillar = tank.castRay({1.0, 1.0}, {1.0, 0.0}, 10.0);
  ASSERT_TRUE(pillar.has_value());
  EXPECT_NEAR(pillar->distance_m, 1.0, 1e-12);
  EXPECT_NEAR(pillar->cos_incidence, 1.0, 1e-12);
  const auto wall = tank.castRay({1.0, 1.0}, {0.0, 1.0}, 10.0);
  ASSERT_TRUE(wall.has_value());
  EXPECT_NEAR(wall->distance_m, 2.0, 1e-12);
  const Eigen::Vector2d diagonal = Eigen::Vector2d(-1.0, -1.0).normalized();
  const auto corner = tank.castRay({1.0, 1.0}, diagonal, 10.0);
  ASSERT_TRUE(corner.has_value());
  EXPECT_NEAR(corner->distance_m, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(corner->cos_incidence, std::cos(kPi / 4), 1e-9);
  EXPECT_FALSE(tank.castRay({1.0, 1.0}, {0.0, 1.0}, 1.5).has_value()) << "beyond max distance";
}

TEST(TankGeometry, ArcLengthIsContinuousAlongTheWall) {
  const TankGeometry tank(test::boxScenario(4.0, 3.0, Pose2(1.0, 1.0, 0.0)));
  const auto a = tank.castRay({1.0, 1.0}, {0.0, -1.0}, 10.0);  // bottom wall, x = 1
  const auto b = tank.castRay({1.0, 1.0}, {1.0, 0.0}, 10.0);   // right wall, y = 1
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(b->s_m - a->s_m, 3.0 + 1.0, 1e-9);
}

TEST(TankGeometry, CornersAreClassifiedFromTheWater) {
  Scenario s = test::boxScenario(4.0, 3.0, Pose2(1.0, 1.0, 0.0));
  s.pillars_m.push_back({{2.0, 2.0}, {2.4, 2.0}, {2.4, 2.4}, {2.0, 2.4}});
  const TankGeometry tank(s);
  ASSERT_EQ(tank.corners().size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const CornerLandmark& c = tank.corners()[i];
    EXPECT_EQ(c.id, static_cast<int>(i));
    if (i < 4) {
      EXPECT_EQ(c.kind, CornerKind::kConcave) << i;
      EXPECT_NEAR(c.open_angle_rad, kPi / 2, 1e-12);
    } else {
      EXPECT_EQ(c.kind, CornerKind::kConvex) << i;
      EXPECT_NEAR(c.open_angle_rad, 1.5 * kPi, 1e-12);
    }
  }
  EXPECT_NEAR(tank.distanceToWalls({1.0, 1.0}), 1.0, 1e-12);
  EXPECT_NEAR(tank.distanceToWalls({2.2, 1.7}), 0.3, 1e-12);
  EXPECT_FALSE(tank.isInOpenWater({2.2, 2.2}));
  EXPECT_TRUE(tank.isInOpenWater({2.2, 1.7}));
}

TEST(TankGeometry, RefusesAnInvalidScenario) {
  Scenario s = test::boxScenario(4.0, 3.0, Pose2(1.0, 1.0, 0.0));
  s.walls_m = {{0, 0}, {4, 3}, {4, 0}, {0, 3}};
  EXPECT_THROW(TankGeometry{s}, std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core
