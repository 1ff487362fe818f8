// A log recorded from a live link holds the vehicle's description bytes; core reads their
// outline as a tankside.TankOutline (core/proto/tankside/tank.proto): the field numbers must
// stay those of tankside.link.VehicleDescription.
#include <gtest/gtest.h>

#include "tankside/link.pb.h"
#include "tankside/tank.pb.h"

namespace tankside::net {
namespace {

TEST(TankOutlineWire, TheVehicleDescriptionsOutlineReadsAsATankOutline) {
  link::VehicleDescription d;
  d.set_name("simulated paper-room");
  d.set_kind("simulation");
  (*d.mutable_properties())["scenario"] = "paper-room";
  d.mutable_start()->set_x_m(1.0);
  d.set_command_timeout_s(0.5);
  for (int k = 0; k < 2; ++k) {
    link::Polygon* p = d.add_outline();
    for (int i = 0; i < 4; ++i) {
      auto* v = p->add_vertices();
      v->set_x_m(10.0 * k + i);
      v->set_y_m(-i);
    }
  }
  TankOutline outline;
  ASSERT_TRUE(outline.ParseFromString(d.SerializeAsString()));
  EXPECT_EQ(outline.name(), "simulated paper-room");
  ASSERT_EQ(outline.polygons_size(), 2);
  ASSERT_EQ(outline.polygons(1).vertices_size(), 4);
  EXPECT_DOUBLE_EQ(outline.polygons(1).vertices(3).x_m(), 13.0);
  EXPECT_DOUBLE_EQ(outline.polygons(1).vertices(3).y_m(), -3.0);
}

}  // namespace
}  // namespace tankside::net
