#include "tankside/core/eval/rangefinder_accuracy_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tankside/core/laser/laser_rangefinder.h"
#include "tankside/core/model/angle.h"
#include "tankside/core/sim/sim_random.h"
#include "tankside/core/sim/tank_geometry.h"

namespace tankside::core {

namespace {

// 7 m x 6 m with a 2 m x 2 m notch (an outside corner) and a square pillar: long straight
// walls for far readings, inside and outside corners, walls seen obliquely.
Scenario studyTank() {
  Scenario s;
  s.name = "rangefinder-study";
  s.walls_m = {{0.0, 0.0}, {7.0, 0.0}, {7.0, 4.0}, {5.0, 4.0}, {5.0, 6.0}, {0.0, 6.0}};
  s.pillars_m = {{{2.6, 2.6}, {3.4, 2.6}, {3.4, 3.4}, {2.6, 3.4}}};
  s.start = Pose2(1.0, 1.0, 0.0);
  s.waypoints_m = {{2.0, 1.0}};
  return s;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < values.size() ? values[i] * (1.0 - f) + values[i + 1] * f : values[i];
}

// Scored and lineless tallies of one method, and the errors behind its percentiles.
struct Tally {
  RangefinderMethodStats stats;
  std::vector<double> errors;
  int within = 0;
  double elapsed_ms = 0.0;
  int frames = 0;

  void merge(const Tally& other) {
    stats.scored_segments += other.stats.scored_segments;
    stats.valid_segments += other.stats.valid_segments;
    stats.lineless_segments += other.stats.lineless_segments;
    stats.false_valid += other.stats.false_valid;
    for (const auto& [reason, n] : other.stats.invalid_reasons) stats.invalid_reasons[reason] += n;
    for (int b = 0; b < 3; ++b) {
      stats.band_scored[b] += other.stats.band_scored[b];
      stats.band_valid[b] += other.stats.band_valid[b];
    }
    errors.insert(errors.end(), other.errors.begin(), other.errors.end());
    within += other.within;
    elapsed_ms += other.elapsed_ms;
    frames += other.frames;
  }
  RangefinderMethodStats finish() const {
    RangefinderMethodStats s = stats;
    s.median_relative_error = percentile(errors, 0.5);
    s.p90_relative_error = percentile(errors, 0.9);
    s.within_2_sigma = errors.empty() ? 0.0 : static_cast<double>(within) / static_cast<double>(errors.size());
    s.mean_elapsed_ms = frames > 0 ? elapsed_ms / frames : 0.0;
    return s;
  }
};

// A pose whose camera faces a wall point at a depth drawn evenly from the range.
Pose2 drawPose(const TankGeometry& tank, const ForwardCameraOptions& camera, double min_depth,
               double max_depth, SimRandom& random) {
  const auto& walls = tank.segments();
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const WallSegment& wall = walls[static_cast<std::size_t>(random.below(walls.size()))];
    const Eigen::Vector2d target = wall.start_m + random.uniform(0.05, 0.95) * (wall.end_m - wall.start_m);
    const double depth = random.uniform(min_depth, max_depth);
    // Look at the wall from within 55 degrees of its normal.
    const double normal_angle = std::atan2(wall.normal.y(), wall.normal.x());
    const double from = normal_angle + random.uniform(-0.96, 0.96);
    const Eigen::Vector2d camera_position = target + depth * Eigen::Vector2d(std::cos(from), std::sin(from));
    const double heading = wrapAngle(from + kPi + random.uniform(-0.3, 0.3));
    const Pose2 world_from_camera(camera_position.x(), camera_position.y(), heading);
    const Pose2 world_from_body =
        world_from_camera * Pose2(camera.offset_x_m, camera.offset_y_m, camera.yaw_offset_rad).inverse();
    if (!tank.isInOpenWater(world_from_body.translation()) || !tank.isInOpenWater(camera_position)) continue;
    if (tank.distanceToWalls(world_from_body.translation()) < 0.2 || tank.distanceToWalls(camera_position) < 0.1) continue;
    // The wall must really be the first thing along the axis, near the drawn depth.
    const auto hit = tank.castRay(camera_position, world_from_camera.rotation().col(0), 2.0 * max_depth);
    if (!hit || hit->distance_m < 0.8 * min_depth) continue;
    return world_from_body;
  }
  throw std::logic_error("rangefinder study: no pose found");
}

// The true depth at undistorted column u, interpolated; NaN without a wall.
double depthAt(const std::vector<double>& depths, double u) {
  const double clamped = std::clamp(u, 0.0, static_cast<double>(depths.size() - 1));
  const std::size_t i = static_cast<std::size_t>(clamped);
  const std::size_t j = std::min(i + 1, depths.size() - 1);
  const double f = clamped - static_cast<double>(i);
  return depths[i] * (1.0 - f) + depths[j] * f;
}

void score(const LaserScan& scan, const std::vector<double>& depths, const RangefinderStudyOptions& options,
           double segment_px, bool lasers_off, Tally& tally) {
  for (const LaserSegment& segment : scan.segments) {
    const int u0 = static_cast<int>(std::ceil(segment.index * segment_px - 1e-9));
    const int u1 = std::min(static_cast<int>(depths.size()), static_cast<int>(std::ceil((segment.index + 1) * segment_px - 1e-9)));
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    bool any_wall = false;
    bool all_wall = true;
    for (int u = u0; u < u1; ++u) {
      const double d = depths[static_cast<std::size_t>(u)];
      if (std::isfinite(d)) {
        any_wall = true;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      } else {
        all_wall = false;
      }
    }
    if (lasers_off || !any_wall) {
      ++tally.stats.lineless_segments;
      tally.stats.false_valid += segment.valid() ? 1 : 0;
      continue;
    }
    if (!all_wall || lo < options.min_depth_m || hi > options.max_depth_m || (hi - lo) / lo > options.max_depth_variation) {
      continue;
    }
    ++tally.stats.scored_segments;
    const double centre_depth = depthAt(depths, segment.centre_column_px);
    const int band = centre_depth < 2.0 ? 0 : centre_depth < 3.5 ? 1 : 2;
    ++tally.stats.band_scored[band];
    tally.stats.band_valid[band] += segment.valid() ? 1 : 0;
    if (!segment.valid()) {
      ++tally.stats.invalid_reasons[segmentValidityName(segment.validity)];
      continue;
    }
    ++tally.stats.valid_segments;
    const double truth = depthAt(depths, segment.centre_column_px);
    const double error = segment.depth_m - truth;
    tally.errors.push_back(std::abs(error) / truth);
    tally.within += std::abs(error) <= 2.0 * segment.sigma_m ? 1 : 0;
  }
}

}  // namespace

std::vector<RangefinderCondition> standardRangefinderConditions() {
  return {
      {"air", "in air, a lit room: no absorption, no veiling light",
       [](ForwardCameraOptions& o) {
         o.attenuation_per_m = 0.0;
         o.backscatter = 0.0;
         o.ambient_dn = 120.0;
         o.water_depth_m = 2.0;
       }},
      {"clear-water", "clear tank water, the simulator's defaults", [](ForwardCameraOptions&) {}},
      {"turbid", "turbid water: strong attenuation and backscatter",
       [](ForwardCameraOptions& o) {
         o.attenuation_per_m = 0.25;
         o.backscatter = 1.8;
       }},
      {"veiling-light", "bright daylight scattered by the water",
       [](ForwardCameraOptions& o) {
         o.ambient_dn = 150.0;
         o.backscatter = 2.5;
       }},
      {"caustics", "moving caustic light on walls and floor",
       [](ForwardCameraOptions& o) {
         o.ambient_dn = 110.0;
         o.caustics = 1.0;
       }},
      {"bright-surface", "shallow water: the bright surface is in view, brighter than the lines",
       [](ForwardCameraOptions& o) {
         o.ambient_dn = 110.0;
         o.water_depth_m = 0.55;
         o.surface_brightness = 4.0;
       }},
      {"green-distractors", "green tape, pipes and algae on the walls",
       [](ForwardCameraOptions& o) { o.green_distractors = 60; }},
      {"dim-laser", "the lower laser at 30 % of the upper one's power",
       [](ForwardCameraOptions& o) { o.laser.lower_power_ratio = 0.3; }},
      {"glints", "a specular glint on the lines in nearly every frame",
       [](ForwardCameraOptions& o) { o.glint_rate_hz = 45.0; }},
  };
}

RangefinderStudyResult runRangefinderStudy(const RangefinderStudyOptions& options,
                                           const LaserRangefinderOptions& base,
                                           const std::vector<RangefinderCondition>& conditions) {
  const Scenario scenario = studyTank();
  const TankGeometry tank(scenario);
  RangefinderStudyResult result;
  Tally overall[2];
  std::uint64_t condition_seed = options.seed;
  for (const RangefinderCondition& condition : conditions) {
    ForwardCameraOptions camera;
    // The study measures finding the lines, against the geometry the rangefinder is
    // calibrated with: the lasers mounted exactly so.
    camera.laser.makeClean();
    camera.laser.peak_dn_at_1m = options.laser_peak_dn_at_1m;
    condition.apply(camera);
    LaserRangefinderOptions method_options[2] = {base, base};
    method_options[0].method = LaserMethod::kPaper;
    method_options[1].method = LaserMethod::kRefined;
    method_options[0].baseline_m = method_options[1].baseline_m = camera.laser.baseline_m;
    LaserRangefinder rangefinders[2] = {LaserRangefinder(camera.camera(), method_options[0]),
                                        LaserRangefinder(camera.camera(), method_options[1])};
    ++condition_seed;
    ForwardCameraRenderer renderer(camera, tank, deriveSeed(condition_seed, 1));
    ForwardCameraOptions dark_camera = camera;
    dark_camera.laser.peak_dn_at_1m = 0.0;
    ForwardCameraRenderer dark_renderer(dark_camera, tank, deriveSeed(condition_seed, 2));
    SimRandom random(deriveSeed(condition_seed, 3));
    const double segment_px = static_cast<double>(camera.intrinsics.width_px) / base.segments;
    Tally tallies[2];
    const int frames = options.frames_per_condition + options.dark_frames_per_condition;
    for (int f = 0; f < frames; ++f) {
      const bool dark = f >= options.frames_per_condition;
      const Pose2 pose = drawPose(tank, camera, options.min_depth_m, options.max_depth_m, random);
      const cv::Mat image = dark ? dark_renderer.render(pose) : renderer.render(pose);
      const std::vector<double> depths = renderer.trueDepths(pose);
      for (int m = 0; m < 2; ++m) {
        const auto start = std::chrono::steady_clock::now();
        const LaserScan scan = rangefinders[m].measure(image);
        tallies[m].elapsed_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        ++tallies[m].frames;
        score(scan, depths, options, segment_px, dark, tallies[m]);
      }
    }
    result.conditions.push_back({condition.name, tallies[0].finish(), tallies[1].finish()});
    overall[0].merge(tallies[0]);
    overall[1].merge(tallies[1]);
  }
  result.overall = {"all", overall[0].finish(), overall[1].finish()};
  return result;
}

}  // namespace tankside::core
