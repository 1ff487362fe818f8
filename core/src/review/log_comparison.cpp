#include "tankside/core/review/log_comparison.h"

#include <algorithm>
#include <exception>

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/slam/slam_runner.h"

namespace tankside::core {

std::string comparisonTrackLabel(const std::string& run_label, const std::string& filter) {
  return run_label + ":" + filter;
}

const std::vector<ComparisonMetric>& comparisonMetrics() {
  static const std::vector<ComparisonMetric> metrics = {
      {"ate_rmse_m", "ATE RMSE (m)"},     {"rmse_unaligned_m", "RMSE unaligned (m)"},
      {"max_error_m", "max error (m)"},   {"final_error_m", "final error (m)"},
      {"nees_mean", "mean NEES (3 dof)"}, {"runtime_s", "filter runtime (s)"},
      {"steps", "steps"},                 {"landmarks", "landmarks"},
  };
  return metrics;
}

std::optional<double> comparisonValue(const ComparisonResult& result, const std::string& key) {
  const TrajectoryMetrics& m = result.metrics;
  if (key == "ate_rmse_m") return m.ate_rmse_m;
  if (key == "rmse_unaligned_m") return m.rmse_unaligned_m;
  if (key == "max_error_m") return m.max_error_m;
  if (key == "final_error_m") return m.final_error_m;
  if (key == "nees_mean") return m.nees_mean;
  if (key == "runtime_s") return result.runtime_s;
  if (key == "steps") return static_cast<double>(result.steps);
  if (key == "landmarks") return static_cast<double>(result.landmarks);
  return std::nullopt;
}

LogComparisonRun::LogComparisonRun(ComparisonRequest request) : label_(request.label) {
  thread_ = std::thread([this, request = std::move(request)] {
    try {
      run(request);
    } catch (const std::exception& e) {
      const std::lock_guard lock(mutex_);
      error_ = label_ + ": " + e.what();
    }
    {
      const std::lock_guard lock(mutex_);
      worker_ = nullptr;
    }
    finished_ = true;
  });
}

LogComparisonRun::~LogComparisonRun() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

double LogComparisonRun::progress() const { return progress_.load(); }
bool LogComparisonRun::finished() const { return finished_.load(); }
bool LogComparisonRun::cancelled() const { return cancel_.load(); }

void LogComparisonRun::cancel() {
  cancel_ = true;
  const std::lock_guard lock(mutex_);
  // stop() ends runToEnd() at the next event; the thread sees cancel_ and keeps no result.
  if (worker_ != nullptr) worker_->stop();
}

std::optional<ComparisonResult> LogComparisonRun::result() const {
  const std::lock_guard lock(mutex_);
  return result_;
}

std::string LogComparisonRun::error() const {
  const std::lock_guard lock(mutex_);
  return error_;
}

void LogComparisonRun::run(const ComparisonRequest& request) {
  ParameterRegistry registry;
  defineCoreParameters(registry);
  std::vector<std::pair<std::string, ParameterValue>> values(request.values.begin(), request.values.end());
  registry.setAll(values);

  ComparisonResult result;
  result.label = request.label;
  for (const ParameterSpec& spec : registry.specs()) {
    const ParameterValue value = registry.value(spec.name);
    if (!(value == spec.default_value)) result.changed.emplace_back(spec.name, formatParameterValue(value));
  }

  MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  const std::unique_ptr<MissionLogSource> source = MissionLogSource::open(request.log_path, unpaced);
  const SourceDescription description = source->describe();
  const SlamRunOptions run_options = slamRunOptionsFrom(registry);
  SensorPipelineOptions options = sensorPipelineOptionsFrom(registry);
  options.slam = run_options;
  options.known_ids = request.known_ids;
  if (description.forward_camera) options.perception.forward_camera = *description.forward_camera;
  const Pose2 start = description.initial_pose.value_or(Pose2());
  if (!description.initial_pose) result.notes.push_back("the log has no truth: started at the origin");

  PipelineWorkerOptions headless;
  headless.publish = false;
  PipelineWorker worker(*source, options, start, headless);
  {
    const std::lock_guard lock(mutex_);
    if (cancel_) return;
    worker_ = &worker;
  }
  const Stamp first = description.first_stamp.value_or(Stamp());
  const double span_ns = description.first_stamp && description.last_stamp
                             ? static_cast<double>(*description.last_stamp - first)
                             : 0.0;
  worker.runToEnd([&](const SensorEvent& event, const SensorPipeline&) {
    if (span_ns > 0.0) {
      const double at = static_cast<double>(headerOf(event).capture - first) / span_ns;
      progress_ = std::clamp(at, 0.0, 1.0);
    }
  });
  {
    const std::lock_guard lock(mutex_);
    worker_ = nullptr;
  }
  if (cancel_) return;

  const SensorPipeline& pipeline = worker.pipeline();
  const SlamRunner& runner = pipeline.runner();
  result.filter = run_options.filter;
  result.track.filter = comparisonTrackLabel(request.label, run_options.filter);
  result.track.rows = runner.trajectory();
  result.truth = runner.truth();
  result.metrics = evaluateTrajectory(runner.trajectory(), runner.truth());
  result.runtime_s = runner.filterSeconds();
  result.steps = runner.trajectory().size();
  Snapshot snapshot;
  runner.filter().fillSnapshot(snapshot);
  result.landmarks = snapshot.landmarks.size();
  const std::vector<std::string> problems = source->status().problems;
  if (!problems.empty()) {
    result.notes.push_back(std::to_string(problems.size()) + " problems in the log; what they touched was skipped");
  }
  if (result.truth.empty()) result.notes.push_back("the log has no truth: accuracy metrics are empty");
  progress_ = 1.0;
  const std::lock_guard lock(mutex_);
  result_ = std::move(result);
}

}  // namespace tankside::core
