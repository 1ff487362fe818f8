#include "tankside/core/features/feature_parameters.h"

#include <cstdint>
#include <string>

#include "tankside/core/model/angle.h"

namespace tankside::core {

namespace {

// One tunable number with its value and reason per profile. The table is the single source
// of the defaults: the options structs' presets and the registry are both built from it.
//
// Rangefinder: the seed paper's laser-line sensor; with the simulated camera (f = 560 px,
// laser baseline b = 0.10 m) the range sigma is z^2 / (f b) * sigma_sep, about 0.04 m at 2 m
// for a 0.5 px separation error and growing with z^2; 23 readings over a ~59 degree view are
// 0.045 rad apart (9 cm at 2 m); the tank is 3 m x 3.5 m, so ranges are 0.3-4.5 m.
// Dense: a SICK-LMS-class planar scanner, 1 or 0.5 degree beams, about 1 cm range noise plus
// 1 cm quantisation, offices and corridors out to 10 m or more.
enum class Kind { kReal, kInteger };

struct Tunable {
  const char* field;
  const char* unit;
  double minimum;
  double maximum;
  Kind kind;
  double rangefinder;
  const char* rangefinder_reason;
  double dense;
  const char* dense_reason;
  void (*apply)(FeatureOptions&, double);
  double (*read)(const FeatureOptions&);
};

const Tunable kTunables[] = {
    {"neighbourhood_m", "m", 0.01, 10.0, Kind::kReal,
     0.4, "radius of the points that seed a line; holds min_inliers readings out to 4 m",
     0.5, "radius of the points that seed a line; holds min_inliers 1 degree beams out to 5.5 m",
     [](FeatureOptions& o, double v) { o.lines.neighbourhood_m = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.neighbourhood_m); }},
    {"neighbourhood_readings", "", 0.0, 1000.0, Kind::kInteger,
     0.0, "0: a seed's neighbourhood is every point within neighbourhood_m, as in the paper",
     4.0, "a seed's neighbourhood is the readings within 4 beams of it (9 points), whatever "
          "the range; a fixed radius holds too few 1 degree beams beyond 4 m",
     [](FeatureOptions& o, double v) { o.lines.neighbourhood_readings = static_cast<int>(v); },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.neighbourhood_readings); }},
    {"inlier_distance_m", "m", 0.001, 1.0, Kind::kReal,
     0.08, "greatest distance of a point from its line; 2 sigma of the range noise at 2 m",
     0.05, "greatest distance of a point from its line; 3 sigma of ~1.5 cm noise and wall texture",
     [](FeatureOptions& o, double v) { o.lines.inlier_distance_m = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.inlier_distance_m); }},
    {"min_inliers", "", 3.0, 100000.0, Kind::kInteger,
     4.0, "fewest points on a line; a 0.5 m wall at 2 m gives ~5 readings",
     8.0, "fewest points on a line; a 0.5 m wall at 3.5 m spans 8 beams, fewer is clutter",
     [](FeatureOptions& o, double v) { o.lines.min_inliers = static_cast<int>(v); },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.min_inliers); }},
    {"min_neighbourhood_inlier_fraction", "", 0.0, 1.0, Kind::kReal,
     0.7, "share of a seed's neighbourhood on its fit; lower lets lines straddle corners",
     0.8, "share of a seed's neighbourhood on its fit; dense points on a wall are nearly all on it",
     [](FeatureOptions& o, double v) { o.lines.min_neighbourhood_inlier_fraction = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.min_neighbourhood_inlier_fraction); }},
    {"max_gap_m", "m", 0.01, 10.0, Kind::kReal,
     0.5, "a larger gap between neighbouring inliers splits a line; 3 reading spacings at 3.5 m",
     0.4, "a larger gap splits a line; below a doorway (0.7 m), above 1 degree spacing at 10 m",
     [](FeatureOptions& o, double v) { o.lines.max_gap_m = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.max_gap_m); }},
    {"max_skipped_readings", "", 0.0, 1000.0, Kind::kInteger,
     0.0, "more off-line readings between two inliers split a line; with 23 readings, "
          "any valid reading off a wall means the wall is not there",
     1.0, "more off-line readings between two inliers split a line; 1 forgives one mixed pixel",
     [](FeatureOptions& o, double v) { o.lines.max_skipped_readings = static_cast<int>(v); },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.max_skipped_readings); }},
    {"min_line_length_m", "m", 0.0, 10.0, Kind::kReal,
     0.2, "shortest line kept; shorter ones fix no direction at this noise",
     0.3, "shortest line kept; shorter ones are mostly furniture and people",
     [](FeatureOptions& o, double v) { o.lines.min_line_length_m = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.min_line_length_m); }},
    {"candidates_per_line", "", 1.0, 1000.0, Kind::kInteger,
     6.0, "lines found by separate draws that compete, the one with most points kept; "
          "stops a diagonal across a corner from winning",
     6.0, "lines found by separate draws that compete, the one with most points kept; "
          "stops a diagonal across a corner from winning",
     [](FeatureOptions& o, double v) { o.lines.candidates_per_line = static_cast<int>(v); },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.candidates_per_line); }},
    {"max_failed_draws", "", 1.0, 100000.0, Kind::kInteger,
     23.0, "draws in a row without a line before the search stops; one per reading",
     60.0, "draws in a row without a line before the search stops; a third of a 180-beam scan",
     [](FeatureOptions& o, double v) { o.lines.max_failed_draws = static_cast<int>(v); },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.max_failed_draws); }},
    {"default_range_sigma_m", "m", 0.0001, 1.0, Kind::kReal,
     0.04, "range sigma of readings that carry none; the rangefinder's at 2 m",
     0.015, "range sigma of readings that carry none; noise plus quantisation of a SICK-class scanner",
     [](FeatureOptions& o, double v) { o.lines.default_range_sigma_m = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.default_range_sigma_m); }},
    {"bearing_sigma_rad", "rad", 0.0, 0.5, Kind::kReal,
     0.002, "bearing sigma of every reading; about 1 px of principal point error at f = 560 px",
     0.001, "bearing sigma of every reading; encoder jitter of the scanner's mirror",
     [](FeatureOptions& o, double v) { o.lines.bearing_sigma_rad = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.lines.bearing_sigma_rad); }},
    {"min_corner_angle_rad", "rad", 0.01, kPi / 2, Kind::kReal,
     0.785, "smallest angle between two lines that make a corner; at 45 degrees the corner "
            "is 1.4x as uncertain as the lines",
     0.785, "smallest angle between two lines that make a corner; at 45 degrees the corner "
            "is 1.4x as uncertain as the lines",
     [](FeatureOptions& o, double v) { o.corners.min_corner_angle_rad = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.corners.min_corner_angle_rad); }},
    {"corner_max_endpoint_distance_m", "m", 0.01, 5.0, Kind::kReal,
     0.3, "a corner lies within this of an end of both lines; 2 reading spacings at 3.5 m",
     0.25, "a corner lies within this of an end of both lines; 2 beam spacings at 7 m",
     [](FeatureOptions& o, double v) { o.corners.corner_max_endpoint_distance_m = v; },
     [](const FeatureOptions& o) { return static_cast<double>(o.corners.corner_max_endpoint_distance_m); }},
};

FeatureOptions presetOf(FeatureProfile profile) {
  FeatureOptions options;
  for (const Tunable& t : kTunables) {
    t.apply(options, profile == FeatureProfile::kDense ? t.dense : t.rangefinder);
  }
  return options;
}

std::string nameOf(FeatureProfile profile, const Tunable& t) {
  return std::string("features.") + featureProfileName(profile) + "." + t.field;
}

// Each value against its spec (the ranges are the same for both profiles).
void checkFeatureRanges(const FeatureOptions& options) {
  const ParameterRegistry& specs = parameterCatalogue<defineFeatureParameters>();
  for (const Tunable& t : kTunables) {
    const std::string name = nameOf(FeatureProfile::kRangefinder, t);
    const double value = t.read(options);
    if (t.kind == Kind::kInteger) {
      requireParameterValue(specs, name, static_cast<std::int64_t>(value));
    } else {
      requireParameterValue(specs, name, value);
    }
  }
}

}  // namespace

void checkLineRanges(const LineExtractorOptions& lines) {
  FeatureOptions options;
  options.lines = lines;
  checkFeatureRanges(options);
}

void checkCornerRanges(const CornerDetectorOptions& corners) {
  FeatureOptions options;
  options.corners = corners;
  checkFeatureRanges(options);
}

LineExtractorOptions LineExtractorOptions::rangefinder() {
  return presetOf(FeatureProfile::kRangefinder).lines;
}
LineExtractorOptions LineExtractorOptions::dense() { return presetOf(FeatureProfile::kDense).lines; }
CornerDetectorOptions CornerDetectorOptions::rangefinder() {
  return presetOf(FeatureProfile::kRangefinder).corners;
}
CornerDetectorOptions CornerDetectorOptions::dense() {
  return presetOf(FeatureProfile::kDense).corners;
}

void defineFeatureParameters(ParameterRegistry& registry) {
  registry.define(ParameterSpec::choice(
      "features.profile", "auto", {"auto", "rangefinder", "dense"},
      "which set of values the lines and corners use: laser-line rangefinder, dense laser, or "
      "auto (dense for scans of 60 readings or more)"));
  registry.define(ParameterSpec::integer(
      "features.random_seed", 1, "", 0.0, 2147483647.0,
      "seed of the line search's draws; the same seed gives the same lines on replay"));
  for (FeatureProfile profile : {FeatureProfile::kRangefinder, FeatureProfile::kDense}) {
    const bool dense = profile == FeatureProfile::kDense;
    for (const Tunable& t : kTunables) {
      const double value = dense ? t.dense : t.rangefinder;
      const char* reason = dense ? t.dense_reason : t.rangefinder_reason;
      if (t.kind == Kind::kInteger) {
        registry.define(ParameterSpec::integer(nameOf(profile, t), static_cast<std::int64_t>(value),
                                               t.unit, t.minimum, t.maximum, reason));
      } else {
        registry.define(
            ParameterSpec::real(nameOf(profile, t), value, t.unit, t.minimum, t.maximum, reason));
      }
    }
  }
}

std::optional<FeatureProfile> fixedFeatureProfile(const ParameterRegistry& registry) {
  const std::string profile = registry.text("features.profile");
  if (profile == "dense") return FeatureProfile::kDense;
  if (profile == "rangefinder") return FeatureProfile::kRangefinder;
  return std::nullopt;
}

FeatureProfile profileForScan(std::size_t readings) {
  return readings >= kDenseScanMinReadings ? FeatureProfile::kDense : FeatureProfile::kRangefinder;
}

FeatureOptions featureOptionsFrom(const ParameterRegistry& registry) {
  return featureOptionsFrom(registry, fixedFeatureProfile(registry).value_or(FeatureProfile::kRangefinder));
}

FeatureOptions featureOptionsFrom(const ParameterRegistry& registry, FeatureProfile profile) {
  FeatureOptions options;
  for (const Tunable& t : kTunables) {
    const std::string name = nameOf(profile, t);
    t.apply(options, t.kind == Kind::kInteger ? static_cast<double>(registry.integer(name)) : registry.real(name));
  }
  options.lines.random_seed = static_cast<std::uint64_t>(registry.integer("features.random_seed"));
  try {
    options.check();
  } catch (const std::invalid_argument& e) {
    // The options name their fields alone ("inlier_distance_m"); the registry's names say
    // which profile ("features.dense.inlier_distance_m"), as the panel shows them.
    const std::string message = e.what();
    std::string named;
    std::size_t i = 0;
    while (i < message.size()) {
      const auto word_char = [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; };
      if (!word_char(message[i])) {
        named += message[i++];
        continue;
      }
      std::size_t end = i;
      while (end < message.size() && word_char(message[end])) ++end;
      const std::string word = message.substr(i, end - i);
      const bool after_dot = i > 0 && message[i - 1] == '.';
      const Tunable* field = nullptr;
      for (const Tunable& t : kTunables) {
        if (!after_dot && word == t.field) field = &t;
      }
      named += field != nullptr ? nameOf(profile, *field) : word;
      i = end;
    }
    throw std::invalid_argument(named);
  }
  return options;
}

}  // namespace tankside::core
