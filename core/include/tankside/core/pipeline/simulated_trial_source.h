#pragma once
// The simulated tank trial as an EventSource (event_source.h).
//
// Real time (the station's demo): the trial runs on its own thread at the wall clock's pace,
// as a vehicle would, whether or not the consumer keeps up. Each camera has a latest-only
// mailbox: a frame replaced by a newer one of the same camera before it was pulled is dropped
// and counted; every other event is kept, in order, in a bounded queue whose overflow is
// counted. next() hands out whichever is earliest in capture time, so the order is kept and a
// waiting frame goes out as soon as the events before it have. When the trial ends it starts
// again with the next seed (a kRestart from the scenario's start pose), so the demo keeps
// running.
//
// Not real time (eval, tests): one trial, pulled as fast as the consumer goes, nothing
// dropped, then kEnd: the same events for the same seed, every time.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "tankside/core/pipeline/event_source.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/sim_options.h"
#include "tankside/core/sim/simulated_trial.h"

namespace tankside::core {

struct SimulatedTrialSourceOptions {
  bool real_time = true;
  double speed = 1.0;                // simulated seconds per wall second (real time)
  std::size_t queue_capacity = 4096;  // non-frame events waiting (real time)
};

class SimulatedTrialSource : public EventSource {
 public:
  // Throws std::invalid_argument for a bad scenario, options or speed (before any thread).
  SimulatedTrialSource(Scenario scenario, SimOptions sim, SimulatedTrialSourceOptions options = {});
  ~SimulatedTrialSource() override;  // stops and joins the trial's thread
  SimulatedTrialSource(const SimulatedTrialSource&) = delete;
  SimulatedTrialSource& operator=(const SimulatedTrialSource&) = delete;

  SourceDescription describe() const override;
  SourceItem next(std::chrono::milliseconds timeout) override;
  SourceStatus status() const override;
  void interrupt() override;

  // The trial pulled so far (not real time only; null in real time): its distance and truth.
  const SimulatedTrial* trial() const { return trial_.get(); }
  int lap() const;

 private:
  struct Queued {
    bool restart = false;
    SensorEvent event;
  };
  void run();
  void push(Queued item);

  Scenario scenario_;
  SimOptions sim_;
  SimulatedTrialSourceOptions options_;
  std::unique_ptr<SimulatedTrial> trial_;  // not real time

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Queued> queue_;  // guarded by mutex_: every event but frames, and laps
  std::optional<SensorEvent> forward_mailbox_;   // guarded by mutex_
  std::optional<SensorEvent> downward_mailbox_;  // guarded by mutex_
  SourceStatus status_;       // guarded by mutex_
  int lap_ = 0;               // guarded by mutex_
  bool stop_ = false;         // guarded by mutex_
  bool interrupted_ = false;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace tankside::core
