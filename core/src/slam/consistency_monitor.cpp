#include "tankside/core/slam/consistency_monitor.h"

#include <cmath>
#include <stdexcept>

#include "tankside/core/slam/data_association.h"
#include "tankside/core/slam/slam_parameters.h"

namespace tankside::core {

const char* consistencyStateName(ConsistencyState state) {
  switch (state) {
    case ConsistencyState::kUnknown: return "unknown";
    case ConsistencyState::kConsistent: return "consistent";
    case ConsistencyState::kOverconfident: return "overconfident";
    case ConsistencyState::kPessimistic: return "pessimistic";
  }
  return "unknown";
}

void ConsistencyMonitorOptions::check() const {
  const ParameterRegistry& specs = slamParameterCatalogue();
  requireParameterValue(specs, "slam.consistency_window_dof", window_dof);
  requireParameterValue(specs, "slam.consistency_probability", probability);
}

ConsistencyMonitor::ConsistencyMonitor(const ConsistencyMonitorOptions& options) : options_(options) {
  options_.check();
}

ConsistencyState ConsistencyMonitor::add(double nis, int dof) {
  if (dof <= 0 || !std::isfinite(nis) || nis < 0.0) return ConsistencyState::kUnknown;
  window_.push_back({nis, dof});
  nis_sum_ += nis;
  dof_sum_ += dof;
  // Keep the window at the fewest newest sets that still reach window_dof.
  while (!window_.empty() && dof_sum_ - window_.front().dof >= options_.window_dof) {
    nis_sum_ -= window_.front().nis;
    dof_sum_ -= window_.front().dof;
    window_.pop_front();
  }
  if (dof_sum_ < options_.window_dof) return ConsistencyState::kUnknown;
  const double upper = chiSquareQuantile(options_.probability, dof_sum_);
  const double lower = chiSquareQuantile(1.0 - options_.probability, dof_sum_);
  ++counts_.windows;
  ratio_ = nis_sum_ / dof_sum_;
  upper_ratio_ = upper / dof_sum_;
  if (nis_sum_ > upper) {
    state_ = ConsistencyState::kOverconfident;
    ++counts_.overconfident;
  } else if (nis_sum_ < lower) {
    state_ = ConsistencyState::kPessimistic;
    ++counts_.pessimistic;
  } else {
    state_ = ConsistencyState::kConsistent;
  }
  return state_;
}

void ConsistencyMonitor::restart() {
  window_.clear();
  nis_sum_ = 0.0;
  dof_sum_ = 0;
}

}  // namespace tankside::core
