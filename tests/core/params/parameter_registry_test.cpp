#include "tankside/core/params/parameter_registry.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

void defineSample(ParameterRegistry& r) {
  r.define(ParameterSpec::real("laser.baseline_m", 0.10, "m", 0.01, 1.0, "laser plane spacing"));
  r.define(ParameterSpec::integer("laser.segments", 23, "", 1, 200, "image segments"));
  r.define(ParameterSpec::flag("vo.subpixel", true, "sub-pixel peak"));
  r.define(ParameterSpec::choice("slam.filter", "ekf", {"ekf", "fastslam"}, "filter"));
}

TEST(ParameterRegistry, StartsAtDefaults) {
  ParameterRegistry r;
  defineSample(r);
  EXPECT_DOUBLE_EQ(r.real("laser.baseline_m"), 0.10);
  EXPECT_EQ(r.integer("laser.segments"), 23);
  EXPECT_TRUE(r.flag("vo.subpixel"));
  EXPECT_EQ(r.text("slam.filter"), "ekf");
  EXPECT_EQ(r.names().size(), 4u);
  EXPECT_EQ(r.names().front(), "laser.baseline_m");
}

TEST(ParameterRegistry, DefinitionErrorsAreProgrammingErrors) {
  ParameterRegistry r;
  defineSample(r);
  EXPECT_THROW(r.define(ParameterSpec::flag("vo.subpixel", true, "again")), std::logic_error);
  EXPECT_THROW(r.define(ParameterSpec::flag("Bad Name", true, "")), std::logic_error);
  EXPECT_THROW(r.define(ParameterSpec::real("a.b", 5.0, "", 0.0, 1.0, "default out of range")),
               std::logic_error);
  EXPECT_THROW(r.define(ParameterSpec::choice("a.c", "x", {}, "no choices")), std::logic_error);
}

TEST(ParameterRegistry, RefusedValueLeavesStoredValueAndRevision) {
  ParameterRegistry r;
  defineSample(r);
  r.set("laser.baseline_m", 0.2);
  const auto revision = r.revision();
  try {
    r.set("laser.baseline_m", 5.0);
    FAIL() << "5 m must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("laser.baseline_m"), std::string::npos);
  }
  EXPECT_DOUBLE_EQ(r.real("laser.baseline_m"), 0.2);
  EXPECT_EQ(r.revision(), revision);
}

TEST(ParameterRegistry, CheckExplainsWithoutChanging) {
  ParameterRegistry r;
  defineSample(r);
  EXPECT_FALSE(r.check("laser.segments", std::int64_t{40}).has_value());
  EXPECT_TRUE(r.check("laser.segments", std::int64_t{0}).has_value());
  EXPECT_TRUE(r.check("laser.nope", std::int64_t{1}).has_value());
  EXPECT_EQ(r.integer("laser.segments"), 23);
}

TEST(ParameterRegistry, UnknownNameSuggestsTheClosest) {
  ParameterRegistry r;
  defineSample(r);
  try {
    r.setFromText("laser.segmnets", "5");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'laser.segments'"), std::string::npos)
        << e.what();
  }
}

TEST(ParameterRegistry, AssignmentsAsGivenToSet) {
  ParameterRegistry r;
  defineSample(r);
  r.applyAssignment("laser.segments=31");
  r.applyAssignment("slam.filter = fastslam");
  r.applyAssignment("vo.subpixel=off");
  EXPECT_EQ(r.integer("laser.segments"), 31);
  EXPECT_EQ(r.text("slam.filter"), "fastslam");
  EXPECT_FALSE(r.flag("vo.subpixel"));
  EXPECT_THROW(r.applyAssignment("laser.segments"), ParameterError);
  EXPECT_THROW(r.applyAssignment("=4"), ParameterError);
  EXPECT_THROW(r.applyAssignment("laser.segments=many"), ParameterError);
}

TEST(ParameterRegistry, SetAllIsAllOrNothing) {
  ParameterRegistry r;
  defineSample(r);
  EXPECT_THROW(r.setAll({{"laser.segments", std::int64_t{40}}, {"laser.baseline_m", -1.0}}),
               ParameterError);
  EXPECT_EQ(r.integer("laser.segments"), 23);
  r.setAll({{"laser.segments", std::int64_t{40}}, {"laser.baseline_m", 0.3}});
  EXPECT_EQ(r.integer("laser.segments"), 40);
  EXPECT_DOUBLE_EQ(r.real("laser.baseline_m"), 0.3);
}

TEST(ParameterRegistry, ListenersSeeEachRealChangeOnce) {
  ParameterRegistry r;
  defineSample(r);
  std::vector<std::string> seen;
  const int handle = r.addListener([&](const std::string& name, const ParameterValue&) {
    seen.push_back(name);
  });
  r.set("laser.segments", std::int64_t{24});
  r.set("laser.segments", std::int64_t{24});  // no change, no notification
  r.resetToDefaults();
  r.removeListener(handle);
  r.set("laser.segments", std::int64_t{30});
  EXPECT_EQ(seen, (std::vector<std::string>{"laser.segments", "laser.segments"}));
}

TEST(ParameterRegistry, ConcurrentReadersSeeOnlyAcceptedValues) {
  ParameterRegistry r;
  defineSample(r);
  std::atomic<bool> stop{false};
  std::atomic<int> bad{0};
  std::thread reader([&] {
    while (!stop.load()) {
      const double v = r.real("laser.baseline_m");
      if (v < 0.01 || v > 1.0) ++bad;
    }
  });
  for (int i = 0; i < 2000; ++i) {
    r.set("laser.baseline_m", 0.01 + (i % 100) * 0.009);
    EXPECT_THROW(r.set("laser.baseline_m", 2.0), ParameterError);
  }
  stop = true;
  reader.join();
  EXPECT_EQ(bad.load(), 0);
}

}  // namespace
}  // namespace tankside::core
