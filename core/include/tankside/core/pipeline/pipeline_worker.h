#pragma once
// The one wiring of an event source through the pipeline (architecture.md, "The station's
// spine"), shared by `tankside-cli slam`, `eval`, `deadreckon` and the station.
//
//   MissionLogSource / SimulatedTrialSource / VehicleLinkSource  (event_source.h)
//        -> PipelineWorker: SensorPipeline (perception, SLAM), one event at a time
//        -> StationState per step (station_state.h) -> latest(), a bounded queue, StateHistory
//
// Headless, runToEnd() pulls every event on the calling thread and the caller reads
// pipeline() at the end. In the station, start() runs the same loop on the worker's thread
// and publishes an immutable StationState after every forward frame (and, without forward
// frames, at most every publish_interval_s of log time), after a restart and when a seek's
// re-run is done. The bounded queue of published states counts what no one took in time.
//
// With a registry, the worker reads it as one consistent snapshot whenever its revision
// moved: `laser.*` and `vo.*` take effect at the next frame, everything else at the next
// restart, each module on its own: a refused `fastslam.*` value is reported in the state's
// refusals and leaves live `laser.*` and `vo.*` edits working.
//
// A run (recorded sources) carries the pipeline on from where it is up to a time, or to the
// log's end, without pacing: the whole-log pre-run of a review, or a seek past what was run.
// Nothing is re-run and nothing is dropped, so every state it publishes into the history is
// the one of the uninterrupted run (the station scrubs them back without the pipeline);
// runProgress() says how far it is, cancelRun() stops it where it is.
//
// A seek (seekable sources) restores the history's last checkpoint at or before the target
// (a copy of the pipeline), seeks the source there and re-runs the stretch up to the target
// without pacing, so the state at the target is the one an uninterrupted run gives. A loop
// range seeks back to its start whenever the run passes its end.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/event_source.h"
#include "tankside/core/pipeline/sensor_pipeline.h"
#include "tankside/core/pipeline/station_state.h"

namespace tankside::core {

class StateHistory;

// The parameters of `registry` that the per-module `refusals` (module -> reason) name, each
// with its module's reason: the fields a view marks as refused.
std::map<std::string, std::string> refusedParameters(const ParameterRegistry& registry,
                                                     const std::map<std::string, std::string>& refusals);

struct PipelineWorkerOptions {
  bool publish = true;                   // build StationStates (the station)
  std::size_t queue_capacity = 256;      // published states kept for takePublished()
  double publish_interval_s = 1.0 / 30;  // log time between states without forward frames
  double checkpoint_interval_s = 5.0;    // log time between checkpoints (with a history)
  std::chrono::milliseconds poll{20};    // longest wait on the source before looking at requests
};

class PipelineWorker {
 public:
  using EventObserver = std::function<void(const SensorEvent& event, const SensorPipeline& pipeline)>;

  // `source`, `registry` and `history` (both optional) must outlive the worker. Throws
  // std::invalid_argument when the pipeline refuses `options`.
  PipelineWorker(EventSource& source, const SensorPipelineOptions& options, const Pose2& start,
                 PipelineWorkerOptions worker = {}, const ParameterRegistry* registry = nullptr,
                 StateHistory* history = nullptr);
  ~PipelineWorker();  // stops and joins
  PipelineWorker(const PipelineWorker&) = delete;
  PipelineWorker& operator=(const PipelineWorker&) = delete;

  // On the calling thread: every event until the source ends (or stop() from another
  // thread), `on_event` after each one is processed. Throws what the pipeline throws.
  void runToEnd(const EventObserver& on_event = {});
  // The pipeline as the last event left it (after runToEnd(), or once stopped).
  const SensorPipeline& pipeline() const { return *pipeline_; }

  // The same loop on the worker's own thread, `on_event` (on that thread) after each event.
  void start(EventObserver on_event = {});
  void stop();

  // Any thread.
  StationStatePtr latest() const;
  std::vector<StationStatePtr> takePublished();
  PipelineCounters counters() const;
  std::string error() const;  // why the worker stopped, if it did
  // Seekable sources only: re-run to `to` from the nearest checkpoint (see above).
  void seek(Stamp to);
  // While the source is paused: process events up to and including the next forward frame
  // (the next event when the source has shown no forward frame).
  void stepFrame();
  void setLoop(std::optional<std::pair<Stamp, Stamp>> range);
  bool catchingUp() const;

  // Recorded sources, while the source is paused: process every event captured before
  // `until` (nullopt: to the end) at once, then hold again (see above).
  void runTo(std::optional<Stamp> until = std::nullopt);
  void cancelRun();
  struct RunProgress {
    bool running = false;
    Stamp from;  // where the run began
    Stamp at;    // the last event processed
    Stamp to;    // its target (the log's end for a run to the end)
    double fraction() const;  // of the way from `from` to `to`, in [0, 1]
  };
  RunProgress runProgress() const;

 private:
  void loop(bool until_end, const EventObserver& on_event);
  void handleRequests();
  void doSeek(Stamp to);
  void processEvent(SensorEvent event, const EventObserver& on_event);
  void restartPipeline(const Pose2& start);
  void refreshLiveOptions();
  void publish();
  bool stopping() const;

  EventSource& source_;
  SourceDescription description_;
  SensorPipelineOptions options_;  // in force (laser/vo live, slam from the last restart)
  std::optional<SlamRunOptions> next_slam_;  // accepted for the next restart
  Pose2 start_;
  PipelineWorkerOptions worker_;
  const ParameterRegistry* registry_;
  StateHistory* history_;
  std::optional<SensorPipeline> pipeline_;

  // Worker thread only.
  std::uint64_t revision_ = 0;
  std::shared_ptr<const ForwardFrame> forward_;
  std::shared_ptr<const LaserScan> laser_;
  Stamp laser_stamp_;
  std::shared_ptr<const DownwardFrame> downward_;
  std::optional<VoFrameResult> vo_;
  std::optional<Stamp> last_stamp_;
  std::optional<Stamp> last_checkpoint_;
  std::optional<Stamp> last_publish_;
  bool saw_forward_ = false;
  bool step_pending_ = false;
  bool catching_up_local_ = false;
  Stamp target_;
  int awaiting_restarts_ = 0;
  bool end_published_ = false;

  mutable std::mutex mutex_;
  std::thread thread_;
  bool stop_ = false;                                   // guarded by mutex_
  std::optional<Stamp> seek_request_;                   // guarded by mutex_
  int step_requests_ = 0;                               // guarded by mutex_
  std::optional<Stamp> run_request_;                    // guarded by mutex_
  bool cancel_request_ = false;                         // guarded by mutex_
  RunProgress run_;                                     // guarded by mutex_
  std::optional<std::pair<Stamp, Stamp>> loop_;         // guarded by mutex_
  bool catching_up_ = false;                            // guarded by mutex_
  StationStatePtr latest_;                              // guarded by mutex_
  std::deque<StationStatePtr> queue_;                   // guarded by mutex_
  PipelineCounters counters_;                           // guarded by mutex_
  std::map<std::string, std::string> refusals_;         // guarded by mutex_
  std::map<std::string, std::string> refused_parameters_;  // guarded by mutex_
  std::string error_;                                   // guarded by mutex_
};

}  // namespace tankside::core
