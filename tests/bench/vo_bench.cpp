// Per-frame cost of the downward-camera visual odometry on 640x480 frames of the simulated
// floor, against OpenCV's phaseCorrelate on the same frames in the same run.
//
// One iteration is what each new frame costs in the pipeline: the new frame's preparation
// (greyscale, Table 1 filter, resampling, and for the refined method the smoothed copy)
// plus its match against the previous frame, which was prepared in the previous step.
// phaseCorrelate likewise converts the new frame to floating point and correlates it with
// the already converted previous one. Each benchmark also reports its accuracy on the same
// pairs (counters median_error_px, p90_error_px, valid_fraction), measured once, untimed.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "tankside/core/vo/prepared_frame.h"
#include "tankside/core/vo/shift_estimator.h"
#include "vo_pairs.h"

namespace {

using tankside::core::VoMethod;
using tankside::core::VoOptions;

const std::vector<tankside::test::ShiftPair>& pairs() {
  static const std::vector<tankside::test::ShiftPair> kPairs =
      tankside::test::simulatorFloorPairs(24, 7);
  return kPairs;
}

struct Accuracy {
  std::vector<double> errors_px;
  int valid = 0;
};

void report(benchmark::State& state, Accuracy accuracy) {
  std::sort(accuracy.errors_px.begin(), accuracy.errors_px.end());
  const auto at = [&](double q) {
    if (accuracy.errors_px.empty()) return -1.0;
    return accuracy.errors_px[static_cast<std::size_t>(
        q * static_cast<double>(accuracy.errors_px.size() - 1))];
  };
  state.counters["median_error_px"] = at(0.5);
  state.counters["p90_error_px"] = at(0.9);
  state.counters["valid_fraction"] =
      static_cast<double>(accuracy.valid) / static_cast<double>(pairs().size());
}

// bounded: as the pipeline's stage matches consecutive frames once the motion is known, with
// the shift predicted (here the true one, 1.4 px off) and bounded by what the greatest
// acceleration changes in it (vo.max_acceleration_mps2 1 m/s^2, the velocity measured half a
// frame before the reference, over 1/30 s at 1 mm per pixel, plus vo.prediction_gate_px).
enum class Prediction { kNone, kPredicted, kPredictedAndBounded };
void visualOdometryPerFrame(benchmark::State& state, VoMethod method, bool fixed_threshold = false,
                            Prediction prediction = Prediction::kNone) {
  cv::setNumThreads(1);  // one core, as the target is stated
  VoOptions options;
  options.method = method;
  if (fixed_threshold) {
    // The refined method as it was before the frames' noise set its threshold, a slow
    // alignment could go on, the turn was looked for and a settled alignment accepted.
    options.noise_score_margin = 0.0;
    options.min_score_floor = options.min_score;
    options.refine_continuations = 0;
    options.significance_sigmas = 0.0;
    options.max_rotation_deg = 0.0;
    options.settled_fraction = 0.0;
  }
  std::vector<tankside::core::PreparedFrame> previous;
  std::vector<std::optional<Eigen::Vector2d>> predicted;
  std::vector<std::optional<tankside::core::ShiftPrior>> bound;
  const double frame_s = 1.0 / 30.0;
  const double reach_px =
      options.max_acceleration_mps2 * 1.5 * frame_s * frame_s / options.scale_m_per_px + options.prediction_gate_px;
  for (const auto& pair : pairs()) {
    predicted.emplace_back();
    bound.emplace_back();
    if (prediction == Prediction::kNone) continue;
    predicted.back() = Eigen::Vector2d(pair.du_px + 1.0, pair.dv_px - 1.0);
    if (prediction == Prediction::kPredictedAndBounded) {
      bound.back() = tankside::core::ShiftPrior{*predicted.back(), reach_px};
    }
  }
  Accuracy accuracy;
  for (std::size_t i = 0; i < pairs().size(); ++i) {
    const auto& pair = pairs()[i];
    previous.push_back(tankside::core::prepareFrame(pair.previous, options));
    const auto e = tankside::core::estimateShift(
        previous.back(), tankside::core::prepareFrame(pair.current, options), options, predicted[i], bound[i]);
    if (!e.valid) continue;
    ++accuracy.valid;
    accuracy.errors_px.push_back(std::hypot(e.du_px - pair.du_px, e.dv_px - pair.dv_px));
  }
  // As the pipeline stage does it: the new frame is prepared into buffers kept from before.
  tankside::core::FramePreparer preparer(options);
  tankside::core::PreparedFrame current;
  std::size_t k = 0;
  for (auto _ : state) {
    preparer.prepare(pairs()[k].current, current);
    benchmark::DoNotOptimize(tankside::core::estimateShift(previous[k], current, options, predicted[k], bound[k]));
    k = (k + 1) % pairs().size();
  }
  report(state, accuracy);
}

void BM_VoRefinedPerFrame(benchmark::State& state) {
  visualOdometryPerFrame(state, VoMethod::kRefined);
}
void BM_VoRefinedFixedThresholdPerFrame(benchmark::State& state) {
  visualOdometryPerFrame(state, VoMethod::kRefined, true);
}
// As the stage matched before the bounds: the prediction places the template and lowers the
// correlation needed, nothing bounds the shift.
void BM_VoRefinedPredictedPerFrame(benchmark::State& state) {
  visualOdometryPerFrame(state, VoMethod::kRefined, false, Prediction::kPredicted);
}
void BM_VoRefinedBoundedPerFrame(benchmark::State& state) {
  visualOdometryPerFrame(state, VoMethod::kRefined, false, Prediction::kPredictedAndBounded);
}
void BM_VoPaperPerFrame(benchmark::State& state) {
  visualOdometryPerFrame(state, VoMethod::kPaper);
}

cv::Mat floatGrey(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Mat out;
  grey.convertTo(out, CV_64F);
  return out;
}

void BM_PhaseCorrelatePerFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::Mat window;
  cv::createHanningWindow(window, pairs().front().previous.size(), CV_64F);
  std::vector<cv::Mat> previous;
  Accuracy accuracy;
  for (const auto& pair : pairs()) {
    previous.push_back(floatGrey(pair.previous));
    // phaseCorrelate(a, b): a point at p in a is at p + result in b.
    const cv::Point2d shift = cv::phaseCorrelate(previous.back(), floatGrey(pair.current), window);
    ++accuracy.valid;
    accuracy.errors_px.push_back(std::hypot(shift.x - pair.du_px, shift.y - pair.dv_px));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        cv::phaseCorrelate(previous[k], floatGrey(pairs()[k].current), window));
    k = (k + 1) % pairs().size();
  }
  report(state, accuracy);
}

BENCHMARK(BM_VoRefinedPerFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoRefinedFixedThresholdPerFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoRefinedPredictedPerFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoRefinedBoundedPerFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoPaperPerFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PhaseCorrelatePerFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
