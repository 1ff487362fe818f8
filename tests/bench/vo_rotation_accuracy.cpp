// How well the visual odometry measures the vehicle's turn, on the simulator's trials: each
// valid increment's rotation against the true turn between the two frames it matched (the
// frame truth), and whether its reported variance is honest.
//
//   vo_rotation_accuracy [--scenario FILE.yaml] [--seeds K] [--first-seed S] [--duration S]
//                        [--min-rotation-sigma RAD] [--rows OUT.csv]
//
// A measurement program, not a Google Benchmark and not a test. Per seed and over all: the
// increments, their rotation error (median |e|, RMS, mean = bias), the mean of e^2 / variance
// (1 for an honest variance), the scale error k of e = k * true turn, the share within 2 sigma, the
// heading drift of the summed rotations at the end (and its reported sigma), and the frames whose
// motion was lost. The translation error is given both ways the increment can be read: in the axes
// of the current frame and of the reference frame. --rows writes every increment (seed, t, true
// pose, true turn, measured turn, its variance, measured dx, dy) for a closer look.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "tankside/core/model/angle.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/sim/scenario_loader.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/sim/simulated_trial.h"
#include "tankside/core/vo/visual_odometry_stage.h"
#include "tankside/core/vo/vo_parameters.h"

namespace {

using namespace tankside::core;

struct Errors {
  std::vector<double> rotation_rad;
  std::vector<double> true_rotation_rad;
  std::vector<double> normalised_sq;  // e^2 / reported variance
  std::vector<double> translation_current_m;
  std::vector<double> translation_reference_m;
  double drift_rad = 0.0;  // summed VO rotations minus the true heading change, lost stretches too
  double drift_variance_rad2 = 0.0;  // summed reported variances
  std::uint64_t references_dropped = 0;
};

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double index = q * static_cast<double>(values.size() - 1);
  const auto low = static_cast<std::size_t>(index);
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (index - static_cast<double>(low)) * (values[high] - values[low]);
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? std::nan("") : sum / static_cast<double>(v.size());
}

// Least-squares k of e = k * truth: a scale error of the measured turn.
double scaleError(const std::vector<double>& e, const std::vector<double>& truth) {
  double et = 0.0;
  double tt = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    et += e[i] * truth[i];
    tt += truth[i] * truth[i];
  }
  return tt > 0.0 ? et / tt : std::nan("");
}

double rms(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x * x;
  return v.empty() ? std::nan("") : std::sqrt(sum / static_cast<double>(v.size()));
}

Errors measureSeed(const Scenario& scenario, SimOptions sim, const VoOptions& vo,
                   std::uint64_t seed, std::FILE* rows) {
  sim.seed = seed;
  sim.forward_enabled = false;
  SimulatedTrial trial(scenario, sim);
  VisualOdometryStage stage(vo);
  std::map<std::uint64_t, Pose2> pose_of_sequence;
  std::optional<Pose2> first_pose;
  Pose2 last_pose;
  Errors errors;
  double summed_rad = 0.0;
  while (auto event = trial.next()) {
    const auto* frame = std::get_if<DownwardFrame>(&event->event);
    if (frame == nullptr || !event->downward_truth) continue;
    const Pose2 pose = event->downward_truth->world_from_body;
    if (!first_pose) first_pose = pose;
    last_pose = pose;
    pose_of_sequence[frame->header.sequence] = pose;
    const auto odometry = stage.process(*frame);
    const VoFrameResult& result = stage.lastResult();
    // Only the reference's pose is needed later.
    pose_of_sequence.erase(pose_of_sequence.begin(),
                           pose_of_sequence.lower_bound(result.reference_sequence));
    if (!odometry || !result.motion.rotation_rad) continue;
    const Pose2 reference = pose_of_sequence.at(result.reference_sequence);
    const Pose2 truth = reference.inverse() * pose;  // previous_from_current
    const double e = wrapAngle(*result.motion.rotation_rad - truth.theta());
    errors.rotation_rad.push_back(e);
    errors.true_rotation_rad.push_back(truth.theta());
    errors.normalised_sq.push_back(e * e / result.motion.rotation_variance_rad2);
    summed_rad += *result.motion.rotation_rad;
    if (rows != nullptr) {
      std::fprintf(rows, "%llu,%.4f,%.6f,%.6f,%.6f,%.9e,%.9e,%.6e,%.9e,%.9e\n",
                   static_cast<unsigned long long>(seed), frame->header.capture.seconds(), pose.x(),
                   pose.y(), pose.theta(), truth.theta(), *result.motion.rotation_rad,
                   result.motion.rotation_variance_rad2, result.motion.delta_m.x(),
                   result.motion.delta_m.y());
    }
    errors.drift_variance_rad2 += result.motion.rotation_variance_rad2;
    const Eigen::Vector2d in_current =
        Pose2(0.0, 0.0, -truth.theta()).transformFrom(truth.translation());
    errors.translation_current_m.push_back((result.motion.delta_m - in_current).norm());
    errors.translation_reference_m.push_back((result.motion.delta_m - truth.translation()).norm());
  }
  if (first_pose)
    errors.drift_rad = wrapAngle(summed_rad - (last_pose.theta() - first_pose->theta()));
  errors.references_dropped = stage.counts().references_dropped;
  return errors;
}

void print(const std::string& name, const Errors& e) {
  std::size_t within = 0;
  for (double n : e.normalised_sq) within += n <= 4.0 ? 1 : 0;
  std::printf(
      "%-6s %7zu %12.3e %12.3e %12.3e %9.4f %9.2f %8.1f%% %11.2e %11.2e %10.2e %10.2e %6llu\n",
      name.c_str(), e.rotation_rad.size(),
      percentile(
          [&] {
            std::vector<double> a;
            for (double x : e.rotation_rad) a.push_back(std::abs(x));
            return a;
          }(),
          0.5),
      rms(e.rotation_rad), mean(e.rotation_rad), scaleError(e.rotation_rad, e.true_rotation_rad),
      mean(e.normalised_sq),
      e.normalised_sq.empty()
          ? 0.0
          : 100.0 * static_cast<double>(within) / static_cast<double>(e.normalised_sq.size()),
      e.drift_rad, std::sqrt(e.drift_variance_rad2), percentile(e.translation_current_m, 0.5),
      percentile(e.translation_reference_m, 0.5),
      static_cast<unsigned long long>(e.references_dropped));
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_file =
      std::string(TANKSIDE_SOURCE_DIR) + "/resources/scenarios/paper-room.yaml";
  long seeds = 2;
  long first_seed = 1;
  double duration_s = 0.0;
  double min_rotation_sigma_rad = -1.0;
  std::string rows_file;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help") {
      std::printf(
          "usage: vo_rotation_accuracy [--scenario FILE.yaml] [--seeds K] [--first-seed S] "
          "[--duration S]\n"
          "                            [--min-rotation-sigma RAD] [--rows OUT.csv]\n");
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "vo_rotation_accuracy: %s needs a value\n", arg.c_str());
      return 2;
    }
    const std::string value = argv[++i];
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    const bool numeric = end != value.c_str() && *end == '\0' && std::isfinite(number);
    if (arg == "--scenario") {
      scenario_file = value;
    } else if (arg == "--rows") {
      rows_file = value;
    } else if (!numeric) {
      std::fprintf(stderr, "vo_rotation_accuracy: %s: '%s' is not a number\n", arg.c_str(),
                   value.c_str());
      return 2;
    } else if (arg == "--seeds" && number >= 1) {
      seeds = static_cast<long>(number);
    } else if (arg == "--first-seed" && number >= 0) {
      first_seed = static_cast<long>(number);
    } else if (arg == "--duration" && number >= 0) {
      duration_s = number;
    } else if (arg == "--min-rotation-sigma" && number >= 0) {
      min_rotation_sigma_rad = number;
    } else {
      std::fprintf(stderr, "vo_rotation_accuracy: %s %s is not accepted\n", arg.c_str(),
                   value.c_str());
      return 2;
    }
  }
  try {
    ParameterRegistry registry;
    defineCoreParameters(registry);
    SimOptions sim = simOptionsFrom(registry);
    if (duration_s > 0.0) sim.duration_s = duration_s;
    VoOptions vo = voOptionsFrom(registry);
    if (min_rotation_sigma_rad >= 0.0) vo.min_rotation_sigma_rad = min_rotation_sigma_rad;
    const Scenario scenario = loadScenarioFile(scenario_file);
    std::printf(
        "scenario %s, vo.min_rotation_sigma_rad %.3g; rotation error e = measured - true turn "
        "(rad)\n",
        scenario.name.c_str(), vo.min_rotation_sigma_rad);
    std::printf("%-6s %7s %12s %12s %12s %9s %9s %9s %11s %11s %10s %10s %6s\n", "seed", "incs",
                "median|e|", "rms_e", "mean_e", "scale_e", "e2/var", "in2sigma", "drift_rad",
                "drift_sigma", "dxy_cur_m", "dxy_ref_m", "lost");
    std::FILE* rows = nullptr;
    if (!rows_file.empty()) {
      rows = std::fopen(rows_file.c_str(), "w");
      if (rows == nullptr) {
        std::fprintf(stderr, "vo_rotation_accuracy: %s: cannot write\n", rows_file.c_str());
        return 1;
      }
      std::fprintf(rows, "seed,t,x,y,theta,true_turn,turn,turn_variance,dx,dy\n");
    }
    Errors all;
    for (long s = first_seed; s < first_seed + seeds; ++s) {
      const Errors e = measureSeed(scenario, sim, vo, static_cast<std::uint64_t>(s), rows);
      print(std::to_string(s), e);
      all.rotation_rad.insert(all.rotation_rad.end(), e.rotation_rad.begin(), e.rotation_rad.end());
      all.true_rotation_rad.insert(all.true_rotation_rad.end(), e.true_rotation_rad.begin(),
                                   e.true_rotation_rad.end());
      all.normalised_sq.insert(all.normalised_sq.end(), e.normalised_sq.begin(),
                               e.normalised_sq.end());
      all.translation_current_m.insert(all.translation_current_m.end(),
                                       e.translation_current_m.begin(),
                                       e.translation_current_m.end());
      all.translation_reference_m.insert(all.translation_reference_m.end(),
                                         e.translation_reference_m.begin(),
                                         e.translation_reference_m.end());
      all.drift_rad += std::abs(e.drift_rad) / static_cast<double>(seeds);
      all.drift_variance_rad2 += e.drift_variance_rad2 / static_cast<double>(seeds);
      all.references_dropped += e.references_dropped;
    }
    std::printf(
        "(all: drift_rad is the mean |drift| of the seeds, drift_sigma the mean reported "
        "variance's root)\n");
    print("all", all);
    if (rows != nullptr) std::fclose(rows);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vo_rotation_accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
