#pragma once
// The filter's own check that it is consistent, without ground truth: over a window of the
// last observation sets it sums the normalised innovation squared of the pairings made (each
// against the state before its set) and their degrees of freedom. A consistent filter's sum
// is chi-square distributed with that many degrees of freedom; a sum above the
// `probability` quantile says that the innovations are larger than the filter believes
// (wrong associations, a pose that has drifted away from its covariance), one below the
// lower quantile that the filter is more cautious than it needs to be. The gates have already
// cut the tail of each pairing's NIS, so a window that still exceeds the upper quantile is
// strong evidence.
//
// A window is judged once it holds `window_dof` degrees of freedom (2 per pairing); judging
// then slides with every new set.

#include <cstddef>
#include <deque>
#include <string>

namespace tankside::core {

enum class ConsistencyState {
  kUnknown,        // not enough pairings yet in the window
  kConsistent,     // the windowed NIS is within its chi-square bounds
  kOverconfident,  // above the upper bound: the filter's uncertainty is too small for its errors
  kPessimistic,    // below the lower bound: the uncertainty is larger than the errors
};

const char* consistencyStateName(ConsistencyState state);

struct ConsistencyMonitorOptions {
  int window_dof = 40;         // degrees of freedom a window holds before it is judged
  double probability = 0.999;  // two-sided: bounds at the (1-p) and p quantiles
  void check() const;          // throws std::invalid_argument naming the value
};

struct ConsistencyCounts {
  std::size_t windows = 0;        // judgements made
  std::size_t overconfident = 0;  // ... above the upper bound
  std::size_t pessimistic = 0;    // ... below the lower bound
  std::size_t recoveries = 0;     // recoveries the filter was asked to make
};

class ConsistencyMonitor {
 public:
  explicit ConsistencyMonitor(const ConsistencyMonitorOptions& options = {});

  // One observation set's NIS and degrees of freedom (none paired: dof 0, ignored). Returns
  // the judgement this set completed, kUnknown when it completed none (state() keeps the last).
  ConsistencyState add(double nis, int dof);
  // Starts a new window (after the filter has recovered: the old innovations judged the
  // state as it was).
  void restart();
  void countRecovery() { ++counts_.recoveries; }

  ConsistencyState state() const { return state_; }
  // Windowed NIS per degree of freedom (1 when consistent); 0 before the first judgement.
  double ratio() const { return ratio_; }
  double upperRatio() const { return upper_ratio_; }  // the upper bound per degree of freedom
  const ConsistencyCounts& counts() const { return counts_; }

 private:
  ConsistencyMonitorOptions options_;
  struct Entry {
    double nis;
    int dof;
  };
  std::deque<Entry> window_;
  double nis_sum_ = 0.0;
  int dof_sum_ = 0;
  ConsistencyState state_ = ConsistencyState::kUnknown;
  double ratio_ = 0.0;
  double upper_ratio_ = 0.0;
  ConsistencyCounts counts_;
};

}  // namespace tankside::core
