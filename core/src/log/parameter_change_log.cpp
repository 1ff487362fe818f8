#include "tankside/core/log/parameter_change_log.h"

namespace tankside::core::log {

ParameterChangeLog::ParameterChangeLog(ParameterRegistry& registry, std::string source, std::function<Stamp()> clock)
    : registry_(registry), source_(std::move(source)), queue_(std::make_shared<Queue>()) {
  queue_->clock = std::move(clock);
  listener_ = registry_.addListener([queue = queue_](const std::string& name, const ParameterValue& value) {
    Change change{queue->clock(), name, formatParameterValue(value)};
    const std::lock_guard lock(queue->mutex);
    queue->changes.push_back(std::move(change));
  });
}

ParameterChangeLog::~ParameterChangeLog() { registry_.removeListener(listener_); }

std::size_t ParameterChangeLog::pending() const {
  const std::lock_guard lock(queue_->mutex);
  return queue_->changes.size();
}

std::size_t ParameterChangeLog::writeTo(MissionRecorder& recorder) {
  std::vector<Change> changes;
  {
    const std::lock_guard lock(queue_->mutex);
    changes.swap(queue_->changes);
  }
  std::size_t written = 0;
  for (const Change& c : changes) {
    if (recorder.recordParameterChange(c.time, c.name, c.value, source_).written) {
      ++written;
    } else {
      ++refused_;
    }
  }
  return written;
}

}  // namespace tankside::core::log
