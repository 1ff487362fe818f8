#include "tankside/core/params/parameter_spec.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

TEST(ParameterSpec, NamesAreDottedLowerCaseWords) {
  EXPECT_TRUE(isValidParameterName("laser.threshold"));
  EXPECT_TRUE(isValidParameterName("sim.camera.k1"));
  EXPECT_TRUE(isValidParameterName("ekf.gate_m"));
  EXPECT_FALSE(isValidParameterName(""));
  EXPECT_FALSE(isValidParameterName("Laser.threshold"));
  EXPECT_FALSE(isValidParameterName("laser..threshold"));
  EXPECT_FALSE(isValidParameterName("laser.threshold."));
  EXPECT_FALSE(isValidParameterName(".laser"));
  EXPECT_FALSE(isValidParameterName("laser.2d"));
  EXPECT_FALSE(isValidParameterName("laser threshold"));
}

TEST(ParameterSpec, RangeViolationsNameTheParameterAndLimit) {
  const auto spec = ParameterSpec::real("laser.baseline_m", 0.1, "m", 0.01, 1.0, "baseline");
  EXPECT_FALSE(validateParameterValue(spec, 0.5).has_value());
  const auto low = validateParameterValue(spec, 0.001);
  ASSERT_TRUE(low.has_value());
  EXPECT_NE(low->find("laser.baseline_m"), std::string::npos);
  EXPECT_NE(low->find("minimum 0.01 m"), std::string::npos) << *low;
  const auto high = validateParameterValue(spec, 2.0);
  ASSERT_TRUE(high.has_value());
  EXPECT_NE(high->find("maximum 1 m"), std::string::npos) << *high;
  EXPECT_TRUE(validateParameterValue(spec, std::nan("")).has_value());
  EXPECT_TRUE(validateParameterValue(spec, std::string("wide")).has_value());
  // An integer is a fine value for a real parameter.
  EXPECT_FALSE(validateParameterValue(spec, std::int64_t{1}).has_value());
}

TEST(ParameterSpec, IntegerParameterRefusesFractions) {
  const auto spec = ParameterSpec::integer("laser.segments", 23, "", 1, 200, "segments");
  EXPECT_FALSE(validateParameterValue(spec, std::int64_t{23}).has_value());
  EXPECT_TRUE(validateParameterValue(spec, 23.5).has_value());
  EXPECT_TRUE(validateParameterValue(spec, std::int64_t{0}).has_value());
}

TEST(ParameterSpec, ChoiceRefusesUnknownWords) {
  const auto spec = ParameterSpec::choice("slam.filter", "ekf", {"ekf", "fastslam"}, "filter");
  EXPECT_FALSE(validateParameterValue(spec, std::string("fastslam")).has_value());
  const auto reason = validateParameterValue(spec, std::string("ukf"));
  ASSERT_TRUE(reason.has_value());
  EXPECT_NE(reason->find("'ukf' is not one of ekf, fastslam"), std::string::npos) << *reason;
}

TEST(ParameterSpec, ParsesTextPerType) {
  const auto real = ParameterSpec::real("a.r", 0.0, "", {}, {}, "");
  const auto integer = ParameterSpec::integer("a.i", 0, "", {}, {}, "");
  const auto flag = ParameterSpec::flag("a.f", false, "");
  EXPECT_EQ(parseParameterValue(real, " 0.25 "), ParameterValue(0.25));
  EXPECT_EQ(parseParameterValue(real, "+1e-3"), ParameterValue(1e-3));
  EXPECT_EQ(parseParameterValue(integer, "-7"), ParameterValue(std::int64_t{-7}));
  EXPECT_EQ(parseParameterValue(flag, "Yes"), ParameterValue(true));
  EXPECT_EQ(parseParameterValue(flag, "off"), ParameterValue(false));
  EXPECT_THROW(parseParameterValue(real, "0.25m"), ParameterError);
  EXPECT_THROW(parseParameterValue(real, ""), ParameterError);
  EXPECT_THROW(parseParameterValue(integer, "3.5"), ParameterError);
  EXPECT_THROW(parseParameterValue(flag, "maybe"), ParameterError);
}

TEST(ParameterSpec, FormattedValuesParseBackExactly) {
  const auto real = ParameterSpec::real("a.r", 0.0, "", {}, {}, "");
  for (const double v : {0.1, 1.0, -3.25, 1e-9, 123456.789, 0.30000000000000004}) {
    EXPECT_EQ(parseParameterValue(real, formatParameterValue(v)), ParameterValue(v)) << v;
  }
  EXPECT_EQ(formatParameterValue(1.0), "1.0");
  EXPECT_EQ(formatParameterValue(std::int64_t{23}), "23");
  EXPECT_EQ(formatParameterValue(true), "true");
}

}  // namespace
}  // namespace tankside::core
