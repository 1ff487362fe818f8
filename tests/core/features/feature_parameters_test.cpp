#include "tankside/core/features/feature_parameters.h"

#include <gtest/gtest.h>

#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::core {
namespace {

TEST(FeatureParameters, InClassDefaultsAreTheRangefinderPreset) {
  const LineExtractorOptions in_class;
  const LineExtractorOptions preset = LineExtractorOptions::rangefinder();
  EXPECT_EQ(in_class.neighbourhood_m, preset.neighbourhood_m);
  EXPECT_EQ(in_class.inlier_distance_m, preset.inlier_distance_m);
  EXPECT_EQ(in_class.min_inliers, preset.min_inliers);
  EXPECT_EQ(in_class.min_neighbourhood_inlier_fraction, preset.min_neighbourhood_inlier_fraction);
  EXPECT_EQ(in_class.max_gap_m, preset.max_gap_m);
  EXPECT_EQ(in_class.max_skipped_readings, preset.max_skipped_readings);
  EXPECT_EQ(in_class.min_line_length_m, preset.min_line_length_m);
  EXPECT_EQ(in_class.max_failed_draws, preset.max_failed_draws);
  EXPECT_EQ(in_class.candidates_per_line, preset.candidates_per_line);
  EXPECT_EQ(in_class.default_range_sigma_m, preset.default_range_sigma_m);
  EXPECT_EQ(in_class.bearing_sigma_rad, preset.bearing_sigma_rad);
  const CornerDetectorOptions corners;
  EXPECT_EQ(corners.min_corner_angle_rad, CornerDetectorOptions::rangefinder().min_corner_angle_rad);
  EXPECT_EQ(corners.corner_max_endpoint_distance_m,
            CornerDetectorOptions::rangefinder().corner_max_endpoint_distance_m);
}

TEST(FeatureParameters, PresetsFitTheirSensors) {
  const LineExtractorOptions sparse = LineExtractorOptions::rangefinder();
  const LineExtractorOptions dense = LineExtractorOptions::dense();
  EXPECT_NO_THROW(sparse.check());
  EXPECT_NO_THROW(dense.check());
  EXPECT_GE(sparse.min_inliers, 3);
  EXPECT_LE(sparse.min_inliers, 4);
  EXPECT_GE(dense.min_inliers, 8);
  EXPECT_LE(dense.min_inliers, 15);
  EXPECT_GE(dense.inlier_distance_m, 0.03);
  EXPECT_LE(dense.inlier_distance_m, 0.05);
}

TEST(FeatureParameters, ProfilePicksTheDefaultsSet) {
  ParameterRegistry registry;
  defineFeatureParameters(registry);
  EXPECT_EQ(registry.text("features.profile"), "auto");
  EXPECT_FALSE(fixedFeatureProfile(registry).has_value());
  EXPECT_EQ(profileForScan(23), FeatureProfile::kRangefinder);
  EXPECT_EQ(profileForScan(181), FeatureProfile::kDense);
  FeatureOptions options = featureOptionsFrom(registry);
  EXPECT_EQ(options.lines.min_inliers, LineExtractorOptions::rangefinder().min_inliers);
  EXPECT_EQ(options.lines.random_seed, 1u);

  registry.set("features.profile", std::string("dense"));
  registry.set("features.random_seed", std::int64_t{42});
  options = featureOptionsFrom(registry);
  EXPECT_EQ(options.lines.min_inliers, LineExtractorOptions::dense().min_inliers);
  EXPECT_EQ(options.lines.inlier_distance_m, LineExtractorOptions::dense().inlier_distance_m);
  EXPECT_EQ(options.corners.corner_max_endpoint_distance_m,
            CornerDetectorOptions::dense().corner_max_endpoint_distance_m);
  EXPECT_EQ(options.lines.random_seed, 42u);

  // Each profile keeps its own values: tuning one never changes the other.
  registry.applyAssignment("features.dense.min_inliers=12");
  registry.applyAssignment("features.rangefinder.neighbourhood_m=0.5");
  EXPECT_EQ(featureOptionsFrom(registry).lines.min_inliers, 12);
  EXPECT_EQ(featureOptionsFrom(registry).lines.neighbourhood_m,
            LineExtractorOptions::dense().neighbourhood_m);
  registry.set("features.profile", std::string("rangefinder"));
  EXPECT_EQ(featureOptionsFrom(registry).lines.neighbourhood_m, 0.5);
  EXPECT_EQ(featureOptionsFrom(registry).lines.min_inliers, 4);
}

TEST(FeatureParameters, RangesAndCombinationsAreChecked) {
  ParameterRegistry registry;
  defineFeatureParameters(registry);
  EXPECT_THROW(registry.applyAssignment("features.rangefinder.min_inliers=2"), ParameterError);
  EXPECT_THROW(registry.applyAssignment("features.profile=lidar"), ParameterError);
  EXPECT_TRUE(registry.spec("features.dense.max_gap_m").description.find("doorway") !=
              std::string::npos);
  // Each alone is in range, together they are not: options refuse them by name.
  registry.applyAssignment("features.rangefinder.inlier_distance_m=0.6");
  try {
    featureOptionsFrom(registry);
    FAIL() << "inlier distance above the neighbourhood was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inlier_distance_m"), std::string::npos);
  }
}

TEST(FeatureParameters, CoreParametersIncludeFeatures) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  EXPECT_TRUE(registry.contains("features.profile"));
  EXPECT_TRUE(registry.contains("features.dense.inlier_distance_m"));
  EXPECT_TRUE(registry.contains("features.rangefinder.corner_max_endpoint_distance_m"));
  for (const ParameterSpec& spec : registry.specs()) {
    if (spec.name.rfind("features.", 0) == 0) {
      EXPECT_FALSE(spec.description.empty()) << spec.name;
    }
  }
}

}  // namespace
}  // namespace tankside::core
