#pragma once
// A/B comparison of two parameter sets (or two filters) on one recorded log, for the
// station's Compare dock: each set is one headless run of the log on a thread of its own,
// with the wiring of `tankside-cli compare --init-from-truth` (the log unpaced through
// PipelineWorker::runToEnd, started at its first truth pose, every filter step kept), so the
// dock's table holds the figures `compare` prints for the same two sets, and its tracks are
// those `slam --trajectory` writes. Progress and cancel from any thread.
//
// The metric rows (comparisonMetrics) are shared with `compare`'s Markdown table.

#include <atomic>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tankside/core/params/parameter_spec.h"
#include "tankside/core/review/review_series.h"

namespace tankside::core {

class PipelineWorker;

struct ComparisonRequest {
  std::string log_path;
  std::string label;  // "A", "B": the run's name in the table, on the map and in the plots
  // Every parameter's value for this run (ParameterRegistry::values()); names the registry
  // does not know are refused.
  std::map<std::string, ParameterValue> values;
  bool known_ids = false;
};

struct ComparisonResult {
  std::string label;
  std::string filter;  // slam.filter of the run
  // The values that differ from the defaults, as text (what the table's heading names).
  std::vector<std::pair<std::string, std::string>> changed;
  FilterTrack track;  // every filter step; track.filter is trackLabel(label, filter)
  std::vector<TruthSample> truth;
  TrajectoryMetrics metrics;
  double runtime_s = 0.0;  // the filter's own time (SlamRunner::filterSeconds)
  std::size_t steps = 0;
  std::size_t landmarks = 0;
  std::vector<std::string> notes;  // problems of the log, missing truth
};

// "A:ekf": a compared run's track label, one word, so a plot's bounds ("A:ekf 2-sigma")
// keep their series' owner.
std::string comparisonTrackLabel(const std::string& run_label, const std::string& filter);

// The rows of the comparison table, in order: a result's key (as `slam` names it) and label.
struct ComparisonMetric {
  const char* key;
  const char* label;
};
const std::vector<ComparisonMetric>& comparisonMetrics();
// A metric of `result` by key; nullopt where it has none (no truth).
std::optional<double> comparisonValue(const ComparisonResult& result, const std::string& key);

class LogComparisonRun {
 public:
  // Starts the run at once. Opening the log or building the pipeline can fail: that is
  // error() once finished(), never a throw from here.
  explicit LogComparisonRun(ComparisonRequest request);
  ~LogComparisonRun();  // cancels and joins
  LogComparisonRun(const LogComparisonRun&) = delete;
  LogComparisonRun& operator=(const LogComparisonRun&) = delete;

  const std::string& label() const { return label_; }
  // Of the log's span, in [0, 1].
  double progress() const;
  bool finished() const;
  void cancel();
  bool cancelled() const;
  // Once finished: the result (none when cancelled or failed) and why it failed.
  std::optional<ComparisonResult> result() const;
  std::string error() const;

 private:
  void run(const ComparisonRequest& request);

  std::string label_;
  std::atomic<double> progress_{0.0};
  std::atomic<bool> finished_{false};
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  PipelineWorker* worker_ = nullptr;  // guarded by mutex_, while the run is on
  std::optional<ComparisonResult> result_;  // guarded by mutex_
  std::string error_;                       // guarded by mutex_
  std::thread thread_;
};

}  // namespace tankside::core
