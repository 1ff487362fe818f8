#pragma once
// Every change of a registry's values while a mission log is being recorded: the registry's
// listener queues each change as it is made (on whichever thread made it, with the time the
// clock gives then), and the thread that owns the MissionRecorder writes the queue with
// writeTo() between its other records (a recorder is used by one thread at a time). The
// station attaches one for as long as it records; the mission log then has each edit as a
// /station/parameter_change record, and a split file starts with the set in force.

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/model/stamp.h"
#include "tankside/core/params/parameter_registry.h"

namespace tankside::core::log {

class ParameterChangeLog {
 public:
  // `source` names who changed them ("panel", "preset"); `clock` gives the log time of a change.
  ParameterChangeLog(ParameterRegistry& registry, std::string source, std::function<Stamp()> clock);
  ~ParameterChangeLog();  // stops listening
  ParameterChangeLog(const ParameterChangeLog&) = delete;
  ParameterChangeLog& operator=(const ParameterChangeLog&) = delete;

  // Writes the changes queued so far, in the order they were made; returns how many were
  // written. A change the recorder refused stays counted in refused().
  std::size_t writeTo(MissionRecorder& recorder);
  std::size_t pending() const;
  std::size_t refused() const { return refused_; }

 private:
  struct Change {
    Stamp time;
    std::string name;
    std::string value;
  };
  // Shared with the listener, so that a change notified while this log goes away is harmless.
  struct Queue {
    std::function<Stamp()> clock;
    std::mutex mutex;
    std::vector<Change> changes;  // guarded by mutex
  };
  ParameterRegistry& registry_;
  std::string source_;
  std::shared_ptr<Queue> queue_;
  int listener_ = 0;
  std::size_t refused_ = 0;  // the recording thread's
};

}  // namespace tankside::core::log
