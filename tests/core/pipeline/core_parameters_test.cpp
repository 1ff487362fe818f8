// Every parameter's range is written once, in the registry's definitions (the modules'
// *_parameters.cpp), and the options' check() refuse values through those very specs. These
// tests hold that: a value the registry accepts is accepted by the options it builds (unless a
// combination with another parameter refuses it, and then the reason names both), a value
// just outside is refused by the registry with a reason naming the parameter, and by the
// options' check() the same way.
#include "tankside/core/pipeline/core_parameters.h"

#include <atomic>
#include <cmath>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "tankside/core/features/feature_parameters.h"
#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/scanmatch/scan_match_parameters.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/slam/slam_parameters.h"
#include "tankside/core/slam/slam_runner.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::core {
namespace {

// Every options struct built from the registry, as the pipeline and the commands build them.
void buildAll(const ParameterRegistry& r) {
  laserOptionsFrom(r);
  voOptionsFrom(r);
  slamRunOptionsFrom(r);
  simOptionsFrom(r);
  featureOptionsFrom(r, FeatureProfile::kRangefinder);
  featureOptionsFrom(r, FeatureProfile::kDense);
}

bool numeric(const ParameterSpec& s) {
  return s.type == ParameterType::kInteger || s.type == ParameterType::kReal;
}

ParameterValue valueOf(const ParameterSpec& s, double v) {
  if (s.type == ParameterType::kInteger) return static_cast<std::int64_t>(std::llround(v));
  return v;
}

// The bounds, the default, the sentinel and (integers) the first few values above the minimum
// and below the maximum: where a narrower range or a hole in the algorithm would show.
std::vector<double> insideValues(const ParameterSpec& s) {
  std::vector<double> out;
  const double d = s.type == ParameterType::kInteger ? static_cast<double>(std::get<std::int64_t>(s.default_value))
                                                     : std::get<double>(s.default_value);
  out.push_back(d);
  if (s.sentinel) out.push_back(*s.sentinel);
  if (s.minimum) out.push_back(*s.minimum);
  if (s.maximum) out.push_back(*s.maximum);
  if (s.type == ParameterType::kInteger) {
    for (int k = 1; k <= 4; ++k) {
      if (s.minimum && (!s.maximum || *s.minimum + k <= *s.maximum)) out.push_back(*s.minimum + k);
      if (s.maximum && (!s.minimum || *s.maximum - k >= *s.minimum)) out.push_back(*s.maximum - k);
    }
  } else if (s.minimum && s.maximum) {
    out.push_back(0.5 * (*s.minimum + *s.maximum));
  }
  return out;
}

// How many registry parameters other than `self` the text names.
int otherNamesIn(const ParameterRegistry& r, const std::string& text, const std::string& self) {
  int count = 0;
  for (const std::string& name : r.names()) {
    if (name != self && text.find(name) != std::string::npos) ++count;
  }
  return count;
}

TEST(CoreParameters, EveryValueInsideARangeIsTakenByTheOptionsOrRefusedAsACombination) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  ASSERT_NO_THROW(buildAll(registry)) << "the defaults";
  std::set<std::string> combinations;
  int tried = 0;
  for (const ParameterSpec& spec : registry.specs()) {
    if (!numeric(spec)) continue;
    for (const double v : insideValues(spec)) {
      const std::unique_ptr<ParameterRegistry> copy = registry.snapshot();
      ASSERT_NO_THROW(copy->set(spec.name, valueOf(spec, v))) << spec.name << " = " << v;
      ++tried;
      try {
        buildAll(*copy);
      } catch (const std::exception& e) {
        // Only a combination may refuse a value its own spec accepts: the reason names the
        // parameter and the one it does not fit with.
        const std::string reason = e.what();
        EXPECT_NE(reason.find(spec.name), std::string::npos) << spec.name << " = " << v << ": " << reason;
        EXPECT_GE(otherNamesIn(registry, reason, spec.name), 1)
            << spec.name << " = " << v << " is inside its range and refused alone: " << reason;
        combinations.insert(spec.name);
      }
    }
  }
  EXPECT_GT(tried, 500);
  // The pairs that must fit together, each refused at one end of a member's range.
  const std::set<std::string> expected = {
      "ekf.gate_probability",        "ekf.new_landmark_probability",      "fastslam.gate_probability",
      "fastslam.new_landmark_probability", "laser.max_depth_m",          "laser.min_depth_m",
      "scanmatch.final_pair_distance_m",   "scanmatch.initial_pair_distance_m",
      "features.rangefinder.inlier_distance_m", "features.rangefinder.neighbourhood_m",
      "features.dense.inlier_distance_m",  "features.dense.neighbourhood_m",
      "sim.forward.height_above_floor_m",  "sim.water.depth_m",
  };
  for (const std::string& name : combinations) EXPECT_TRUE(expected.count(name) > 0) << "refused as a combination: " << name;
}

TEST(CoreParameters, JustOutsideARangeTheRegistryRefusesNamingTheParameter) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  for (const ParameterSpec& spec : registry.specs()) {
    if (!numeric(spec)) continue;
    const bool integer = spec.type == ParameterType::kInteger;
    for (const auto& [bound, sign] : {std::pair{spec.minimum, -1.0}, std::pair{spec.maximum, 1.0}}) {
      if (!bound) continue;
      const double step = integer ? 1.0 : std::max(std::abs(*bound) * 1e-9, 1e-12);
      const double outside = *bound + sign * step;
      if (spec.sentinel && outside == *spec.sentinel) continue;
      // Integers in whole steps of their own type (2^53 + 1 is no double).
      const ParameterValue value = integer ? ParameterValue(static_cast<std::int64_t>(*bound) + static_cast<std::int64_t>(sign))
                                           : ParameterValue(outside);
      const std::optional<std::string> reason = registry.check(spec.name, value);
      ASSERT_TRUE(reason.has_value()) << spec.name << " = " << outside;
      EXPECT_EQ(reason->rfind(spec.name + ":", 0), 0u) << *reason;
    }
  }
}

TEST(CoreParameters, TheOptionsRefuseJustOutsideThroughTheSameSpecs) {
  const auto refusal = [](const auto& options) -> std::string {
    try {
      options.check();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  FastSlamOptions fastslam;
  fastslam.particles = 100001;  // once 1e6 in the filter against 1e5 in the registry
  EXPECT_EQ(refusal(fastslam).rfind("fastslam.particles: 100001 is above the maximum 100000", 0), 0u) << refusal(fastslam);
  fastslam = {};
  fastslam.threads = 65;  // once 256 against 64
  EXPECT_EQ(refusal(fastslam).rfind("fastslam.threads:", 0), 0u) << refusal(fastslam);
  fastslam = {};
  for (const int dof : {0, 3, 1000}) {
    fastslam.motion_noise_dof = dof;
    EXPECT_EQ(refusal(fastslam), "accepted") << dof;
  }
  for (const int dof : {1, 2, 1001}) {
    fastslam.motion_noise_dof = dof;
    EXPECT_EQ(refusal(fastslam).rfind("fastslam.motion_noise_dof:", 0), 0u) << refusal(fastslam);
  }
  ParameterRegistry registry;
  defineCoreParameters(registry);
  EXPECT_FALSE(registry.check("fastslam.motion_noise_dof", std::int64_t{0}));
  EXPECT_FALSE(registry.check("fastslam.motion_noise_dof", std::int64_t{3}));
  EXPECT_TRUE(registry.check("fastslam.motion_noise_dof", std::int64_t{2}));  // passed the registry once
  EXPECT_TRUE(registry.check("fastslam.motion_noise_dof", std::int64_t{1}));

  LaserRangefinderOptions laser;
  laser.threshold = 255.5;
  EXPECT_EQ(refusal(laser).rfind("laser.threshold:", 0), 0u) << refusal(laser);
  VoOptions vo;
  vo.resample_factor = 17;
  EXPECT_EQ(refusal(vo).rfind("vo.resample_factor:", 0), 0u) << refusal(vo);
  EkfSlamOptions ekf;
  ekf.association.gate_m = 0.0;
  EXPECT_EQ(refusal(ekf).rfind("ekf.gate_m:", 0), 0u) << refusal(ekf);
  ekf = {};
  ekf.lifecycle.max_landmarks = 5001;
  EXPECT_EQ(refusal(ekf).rfind("ekf.max_landmarks:", 0), 0u) << refusal(ekf);
  ScanMatcherOptions scan;
  scan.heading_search_rad = 3.2;
  EXPECT_EQ(refusal(scan).rfind("scanmatch.heading_search_rad:", 0), 0u) << refusal(scan);
  SlamRunOptions slam;
  slam.compass_window_s = 61.0;
  EXPECT_EQ(refusal(slam).rfind("slam.compass_window_s:", 0), 0u) << refusal(slam);
  slam = {};
  slam.odometry.translation_per_sqrt_m = -0.1;
  EXPECT_EQ(refusal(slam).rfind("motion.translation_per_sqrt_m:", 0), 0u) << refusal(slam);
  LineExtractorOptions lines = LineExtractorOptions::rangefinder();
  lines.min_inliers = 2;
  EXPECT_EQ(refusal(lines).rfind("features.rangefinder.min_inliers:", 0), 0u) << refusal(lines);
}

TEST(CoreParameters, OneLandmarkLimitTheFiltersAndTheRunnerShare) {
  SlamRunOptions options;
  options.filter = "ekf";
  options.ekf.lifecycle.max_landmarks = 7;
  options.fastslam.lifecycle.max_landmarks = 9;
  options.fastslam.particles = 10;
  EXPECT_EQ(SlamRunner(options, Pose2(), false).landmarkLimit(), 7);
  options.filter = "fastslam";
  EXPECT_EQ(SlamRunner(options, Pose2(), false).landmarkLimit(), 9);
  ParameterRegistry registry;
  defineCoreParameters(registry);
  EXPECT_EQ(registry.integer("ekf.max_landmarks"), LandmarkLifecycleOptions{}.max_landmarks);
  EXPECT_EQ(registry.integer("fastslam.max_landmarks"), LandmarkLifecycleOptions{}.max_landmarks);
}

TEST(CoreParameters, RefusalsAreMappedToTheParametersTheyName) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  const std::map<std::string, std::string> refusals = {
      {"slam", "fastslam.new_landmark_probability must be at least fastslam.gate_probability; the filter keeps"},
      {"laser", "laser.min_depth_m 9 m must be below laser.max_depth_m 8 m."},
  };
  const std::map<std::string, std::string> fields = refusedParameters(registry, refusals);
  ASSERT_EQ(fields.size(), 4u);
  EXPECT_EQ(fields.at("fastslam.gate_probability"), refusals.at("slam"));
  EXPECT_EQ(fields.at("fastslam.new_landmark_probability"), refusals.at("slam"));
  EXPECT_EQ(fields.at("laser.max_depth_m"), refusals.at("laser"));  // a sentence's full stop is no name
  EXPECT_EQ(fields.count("slam.gate_probability"), 0u);
  EXPECT_EQ(fields.count("ekf.gate_probability"), 0u);
}

TEST(CoreParameters, ASnapshotIsNeverTornByAPresetLoadedMeanwhile) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  std::atomic<bool> done{false};
  std::thread loader([&] {
    for (int i = 0; i < 2000; ++i) {
      const double near = (i % 2 == 0) ? 0.4 : 1.0;
      registry.setAll({{"laser.min_depth_m", near}, {"laser.max_depth_m", near * 10.0}, {"vo.min_score", near / 2}});
    }
    done = true;
  });
  int snapshots = 0;
  while (!done || snapshots == 0) {
    const std::unique_ptr<ParameterRegistry> s = registry.snapshot();
    const double near = s->real("laser.min_depth_m");
    const bool untouched = s->revision() == 0;
    if (!untouched) {
      EXPECT_DOUBLE_EQ(s->real("laser.max_depth_m"), near * 10.0);
      EXPECT_DOUBLE_EQ(s->real("vo.min_score"), near / 2);
    }
    ++snapshots;
  }
  loader.join();
  EXPECT_GT(snapshots, 0);
}

}  // namespace
}  // namespace tankside::core
