#pragma once
// How accurate the rangefinder is, measured on simulated frames with known wall depths.
//
// For each condition (in air; under water: clear, turbid, strong veiling light, caustics, a
// bright surface in view, green marks on the walls, one laser dimmer than the other, many
// glints), frames are rendered from poses facing a wall at depths spread evenly over
// [min_depth_m, max_depth_m] in an L-shaped tank with a pillar, so that slanted walls and
// corners of both kinds are seen. A segment is scored when its true depth is within the range
// and varies by less than max_depth_variation across it; its error is relative to the true
// depth at its centre column. Segments with no wall in the lasers' reach, and every segment
// of extra frames rendered with the lasers off, count how often a reading is made up.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tankside/core/laser/laser_options.h"
#include "tankside/core/sim/forward_camera_renderer.h"

namespace tankside::core {

struct RangefinderCondition {
  std::string name;
  std::string description;
  std::function<void(ForwardCameraOptions&)> apply;
};

// The conditions listed above, in that order.
std::vector<RangefinderCondition> standardRangefinderConditions();

struct RangefinderStudyOptions {
  int frames_per_condition = 60;
  int dark_frames_per_condition = 20;  // lasers off
  std::uint64_t seed = 1;
  double min_depth_m = 0.4;
  double max_depth_m = 5.0;
  double max_depth_variation = 0.03;  // (max - min) / min of the true depth over a segment
  // The lasers' brightness (sim.laser.peak_dn_at_1m) for every condition: bright enough to be
  // seen at 5 m in clear water, which saturates the lines up close. At the simulator's default
  // (700) lines beyond about 3.5 m under water sink into the sensor noise.
  double laser_peak_dn_at_1m = 2500.0;
};

struct RangefinderMethodStats {
  int scored_segments = 0;       // eligible segments (see above)
  int valid_segments = 0;        // of those, reported valid
  double median_relative_error = 0.0;  // over the valid scored ones; NaN when none
  double p90_relative_error = 0.0;
  double within_2_sigma = 0.0;   // share of valid scored segments with |error| <= 2 sigma_m
  int lineless_segments = 0;     // segments where no line can be seen
  int false_valid = 0;           // of those, reported valid
  double mean_elapsed_ms = 0.0;  // per frame, rendering excluded
  std::map<std::string, int> invalid_reasons;  // why scored segments were not valid
  // Scored and valid segments by true depth: [min, 2 m), [2 m, 3.5 m), [3.5 m, max].
  int band_scored[3] = {0, 0, 0};
  int band_valid[3] = {0, 0, 0};

  double validShare() const {
    return scored_segments > 0 ? static_cast<double>(valid_segments) / scored_segments : 0.0;
  }
};

struct RangefinderConditionResult {
  std::string condition;
  RangefinderMethodStats paper;
  RangefinderMethodStats refined;
};

struct RangefinderStudyResult {
  std::vector<RangefinderConditionResult> conditions;
  RangefinderConditionResult overall;  // every condition's segments pooled
};

// `base` is the rangefinder set-up both methods share (baseline, segments, mounting, ...);
// its method field is ignored. Deterministic for a seed.
RangefinderStudyResult runRangefinderStudy(const RangefinderStudyOptions& options,
                                           const LaserRangefinderOptions& base,
                                           const std::vector<RangefinderCondition>& conditions);

}  // namespace tankside::core
