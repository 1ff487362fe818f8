#include "tankside/core/pipeline/pipeline_worker.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/pipeline/state_history.h"
#include "tankside/core/slam/slam_parameters.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::core {

std::map<std::string, std::string> refusedParameters(const ParameterRegistry& registry,
                                                     const std::map<std::string, std::string>& refusals) {
  std::map<std::string, std::string> out;
  const auto is_name_char = [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.'; };
  for (const auto& [module, reason] : refusals) {
    for (const std::string& name : registry.names()) {
      for (std::size_t at = reason.find(name); at != std::string::npos; at = reason.find(name, at + 1)) {
        const std::size_t end = at + name.size();
        const bool starts = at == 0 || !is_name_char(reason[at - 1]);
        // A name followed by '.' and a letter is a longer name ("a.b" in "a.b.c"); a final '.' ends a sentence.
        const bool ends = end == reason.size() || !is_name_char(reason[end]) ||
                          (reason[end] == '.' && (end + 1 == reason.size() || !is_name_char(reason[end + 1])));
        if (starts && ends) {
          out.emplace(name, reason);
          break;
        }
      }
    }
  }
  return out;
}

PipelineWorker::PipelineWorker(EventSource& source, const SensorPipelineOptions& options, const Pose2& start,
                               PipelineWorkerOptions worker, const ParameterRegistry* registry,
                               StateHistory* history)
    : source_(source),
      description_(source.describe()),
      options_(options),
      start_(start),
      worker_(worker),
      registry_(registry),
      history_(history) {
  if (registry_ != nullptr) revision_ = registry_->revision();
  pipeline_.emplace(options_, start_);
}

PipelineWorker::~PipelineWorker() { stop(); }

bool PipelineWorker::stopping() const {
  const std::lock_guard lock(mutex_);
  return stop_;
}

void PipelineWorker::runToEnd(const EventObserver& on_event) { loop(true, on_event); }

void PipelineWorker::start(EventObserver on_event) {
  if (thread_.joinable()) return;
  {
    const std::lock_guard lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this, on_event = std::move(on_event)] {
    try {
      loop(false, on_event);
    } catch (const std::exception& e) {
      const std::lock_guard lock(mutex_);
      error_ = std::string("the pipeline stopped: ") + e.what();
    }
  });
}

void PipelineWorker::stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  source_.interrupt();
  if (thread_.joinable()) thread_.join();
}

StationStatePtr PipelineWorker::latest() const {
  const std::lock_guard lock(mutex_);
  return latest_;
}

std::vector<StationStatePtr> PipelineWorker::takePublished() {
  const std::lock_guard lock(mutex_);
  std::vector<StationStatePtr> out(queue_.begin(), queue_.end());
  queue_.clear();
  return out;
}

PipelineCounters PipelineWorker::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

std::string PipelineWorker::error() const {
  const std::lock_guard lock(mutex_);
  return error_;
}

bool PipelineWorker::catchingUp() const {
  const std::lock_guard lock(mutex_);
  return catching_up_ || seek_request_.has_value() || run_request_.has_value();
}

void PipelineWorker::seek(Stamp to) {
  {
    const std::lock_guard lock(mutex_);
    seek_request_ = to;
  }
  source_.interrupt();
}

void PipelineWorker::stepFrame() {
  {
    const std::lock_guard lock(mutex_);
    ++step_requests_;
  }
  source_.interrupt();
}

void PipelineWorker::runTo(std::optional<Stamp> until) {
  {
    const std::lock_guard lock(mutex_);
    run_request_ = until.value_or(Stamp::fromNanoseconds(std::numeric_limits<std::int64_t>::max()));
    cancel_request_ = false;
    // Running from the request on, so that no one sees a run asked for as done.
    run_.running = !description_.live;
  }
  source_.interrupt();
}

void PipelineWorker::cancelRun() {
  {
    const std::lock_guard lock(mutex_);
    run_request_.reset();
    cancel_request_ = true;
  }
  source_.interrupt();
}

double PipelineWorker::RunProgress::fraction() const {
  if (to <= from) return running ? 0.0 : 1.0;
  return std::clamp(nanosecondsToSeconds(at - from) / nanosecondsToSeconds(to - from), 0.0, 1.0);
}

PipelineWorker::RunProgress PipelineWorker::runProgress() const {
  const std::lock_guard lock(mutex_);
  return run_;
}

void PipelineWorker::setLoop(std::optional<std::pair<Stamp, Stamp>> range) {
  if (range && range->second < range->first) std::swap(range->first, range->second);
  const std::lock_guard lock(mutex_);
  loop_ = range;
}

void PipelineWorker::loop(bool until_end, const EventObserver& on_event) {
  while (!stopping()) {
    handleRequests();
    SourceItem item = source_.next(worker_.poll);
    switch (item.kind) {
      case SourceItem::Kind::kNone:
        if (catching_up_local_) {  // the source paces again: the re-run reached its target
          catching_up_local_ = false;
          {
            const std::lock_guard lock(mutex_);
            catching_up_ = false;
            if (run_.running) run_.at = run_.to;
            run_.running = false;
          }
          publish();
        }
        break;
      case SourceItem::Kind::kEnd:
        if (until_end) return;
        if (catching_up_local_ || !end_published_) {
          catching_up_local_ = false;
          {
            const std::lock_guard lock(mutex_);
            catching_up_ = false;
            if (run_.running) run_.at = run_.to;
            run_.running = false;
          }
          end_published_ = true;
          publish();
        }
        break;
      case SourceItem::Kind::kRestart:
        if (awaiting_restarts_ > 0) {
          --awaiting_restarts_;  // our own seek, already set up
          break;
        }
        restartPipeline(item.restart_pose);
        if (history_ != nullptr) history_->clear();
        {
          const std::lock_guard lock(mutex_);
          ++counters_.restarts;
        }
        publish();
        break;
      case SourceItem::Kind::kEvent:
        end_published_ = false;
        processEvent(std::move(*item.event), on_event);
        break;
    }
  }
}

void PipelineWorker::handleRequests() {
  std::optional<Stamp> seek_to;
  std::optional<Stamp> run_to;
  bool cancel = false;
  int steps = 0;
  {
    const std::lock_guard lock(mutex_);
    seek_to = seek_request_;
    seek_request_.reset();
    run_to = run_request_;
    run_request_.reset();
    cancel = cancel_request_;
    cancel_request_ = false;
    steps = step_requests_;
    step_requests_ = 0;
    if (seek_to) catching_up_ = description_.seekable;
  }
  if (seek_to && description_.seekable) doSeek(*seek_to);
  if (cancel) {
    source_.cancelFastForward();
    const bool was_running = catching_up_local_;
    catching_up_local_ = false;
    {
      const std::lock_guard lock(mutex_);
      catching_up_ = false;
      run_.running = false;
    }
    if (was_running) publish();
  }
  if (run_to && !description_.live) {
    const Stamp at = last_stamp_.value_or(description_.first_stamp.value_or(Stamp()));
    const std::optional<Stamp> end = description_.last_stamp;
    source_.fastForwardTo(*run_to);
    catching_up_local_ = true;
    target_ = *run_to;
    const std::lock_guard lock(mutex_);
    catching_up_ = true;
    run_.running = true;
    run_.from = at;
    run_.at = at;
    run_.to = end && *end < *run_to ? *end : *run_to;
  }
  if (steps > 0 && !step_pending_) {
    step_pending_ = true;
    source_.stepOnce();
  }
}

void PipelineWorker::restartPipeline(const Pose2& start) {
  // A restart (a new lap, a re-run from the log's start) takes the parameters in force now,
  // also those edited since the last frame was processed (a replay paused at its end).
  if (registry_ != nullptr && pipeline_ && registry_->revision() != revision_) refreshLiveOptions();
  if (next_slam_) options_.slam = *next_slam_;
  pipeline_.emplace(options_, start);
  forward_.reset();
  laser_.reset();
  downward_.reset();
  vo_.reset();
  last_stamp_.reset();
  last_checkpoint_.reset();
  last_publish_.reset();
}

void PipelineWorker::doSeek(Stamp to) {
  std::optional<StateHistory::Checkpoint> checkpoint;
  if (history_ != nullptr) checkpoint = history_->checkpointAtOrBefore(to);
  if (checkpoint) {
    pipeline_.emplace(*checkpoint->pipeline);
    forward_ = checkpoint->forward;
    laser_ = checkpoint->laser;
    laser_stamp_ = checkpoint->laser_stamp;
    downward_ = checkpoint->downward;
    vo_ = checkpoint->vo;
    last_stamp_.reset();
    last_checkpoint_ = checkpoint->stamp;
    last_publish_.reset();
    history_->truncateFrom(checkpoint->stamp);
    source_.seek(checkpoint->stamp);
  } else {
    restartPipeline(start_);
    if (history_ != nullptr) history_->clear();
    source_.seek(description_.first_stamp.value_or(Stamp()));
  }
  ++awaiting_restarts_;
  source_.fastForwardTo(to);
  catching_up_local_ = true;
  target_ = to;
  const std::lock_guard lock(mutex_);
  ++counters_.seeks;
  catching_up_ = true;
}

void PipelineWorker::refreshLiveOptions() {
  // One copy of every value, taken under the registry's lock, and the revision of exactly that
  // copy: a preset loaded meanwhile is either all in it or all in the next one.
  const std::unique_ptr<ParameterRegistry> values = registry_->snapshot();
  revision_ = values->revision();
  std::map<std::string, std::string> refused;
  PerceptionOptions perception = options_.perception;
  try {
    PerceptionOptions candidate = perception;
    candidate.laser = laserOptionsFrom(*values);
    pipeline_->setPerceptionOptions(candidate);
    perception = candidate;
  } catch (const std::exception& e) {
    refused["laser"] = std::string(e.what()) + "; the previous laser.* values stay in force";
  }
  try {
    PerceptionOptions candidate = perception;
    candidate.vo = voOptionsFrom(*values);
    pipeline_->setPerceptionOptions(candidate);
    perception = candidate;
  } catch (const std::exception& e) {
    refused["vo"] = std::string(e.what()) + "; the previous vo.* values stay in force";
  }
  options_.perception = perception;
  try {
    next_slam_ = slamRunOptionsFrom(*values);
  } catch (const std::exception& e) {
    refused["slam"] = std::string(e.what()) + "; the filter keeps its previous settings at the next restart";
  }
  std::map<std::string, std::string> by_parameter = refusedParameters(*values, refused);
  const std::lock_guard lock(mutex_);
  refusals_ = std::move(refused);
  refused_parameters_ = std::move(by_parameter);
}

void PipelineWorker::processEvent(SensorEvent event, const EventObserver& on_event) {
  const Stamp t = headerOf(event).capture;
  // A checkpoint is the pipeline before the first event of a new capture time, so that a
  // seek to that time re-delivers exactly the events after it.
  if (history_ != nullptr && worker_.checkpoint_interval_s > 0.0 && (!last_stamp_ || t > *last_stamp_) &&
      (!last_checkpoint_ || nanosecondsToSeconds(t - *last_checkpoint_) >= worker_.checkpoint_interval_s)) {
    StateHistory::Checkpoint checkpoint;
    checkpoint.stamp = t;
    checkpoint.pipeline = std::make_shared<const SensorPipeline>(*pipeline_);
    checkpoint.forward = forward_;
    checkpoint.laser = laser_;
    checkpoint.laser_stamp = laser_stamp_;
    checkpoint.downward = downward_;
    checkpoint.vo = vo_;
    history_->addCheckpoint(std::move(checkpoint));
    last_checkpoint_ = t;
  }
  const bool forward = std::holds_alternative<ForwardFrame>(event);
  const bool downward = std::holds_alternative<DownwardFrame>(event);
  if ((forward || downward) && registry_ != nullptr && registry_->revision() != revision_) refreshLiveOptions();
  const std::uint64_t refused_before = pipeline_->perception().counts().forward_frames_refused;
  pipeline_->process(event);
  last_stamp_ = t;
  if (on_event) on_event(event, *pipeline_);
  if (forward) {
    saw_forward_ = true;
    const bool refused = pipeline_->perception().counts().forward_frames_refused != refused_before;
    forward_ = std::make_shared<const ForwardFrame>(std::move(std::get<ForwardFrame>(event)));
    laser_ = refused || !pipeline_->perception().lastLaserScan()
                 ? nullptr
                 : std::make_shared<const LaserScan>(*pipeline_->perception().lastLaserScan());
    laser_stamp_ = forward_->header.capture;
  } else if (downward) {
    downward_ = std::make_shared<const DownwardFrame>(std::move(std::get<DownwardFrame>(event)));
    vo_ = pipeline_->perception().visualOdometry().lastResult();
  }
  std::optional<std::pair<Stamp, Stamp>> loop;
  {
    const std::lock_guard lock(mutex_);
    ++counters_.events;
    run_.at = std::max(run_.at, t);
    counters_.forward_frames += forward ? 1 : 0;
    counters_.downward_frames += downward ? 1 : 0;
    loop = loop_;
  }
  bool reached = false;
  if (catching_up_local_ && t >= target_) {
    catching_up_local_ = false;
    reached = true;
    const std::lock_guard lock(mutex_);
    catching_up_ = false;
    run_.running = false;
  }
  if (worker_.publish &&
      (forward || reached || !last_publish_ || nanosecondsToSeconds(t - *last_publish_) >= worker_.publish_interval_s)) {
    publish();
  }
  if (step_pending_) {
    if (forward || !saw_forward_) {
      step_pending_ = false;
    } else {
      source_.stepOnce();
    }
  }
  if (loop && t > loop->second && description_.seekable) {
    const std::lock_guard lock(mutex_);
    if (!seek_request_) seek_request_ = loop->first;
  }
}

void PipelineWorker::publish() {
  if (!worker_.publish) return;
  const SourceStatus source = source_.status();
  pipeline_->setDroppedFrames(source.dropped_frames);
  auto state = std::make_shared<StationState>();
  state->stamp = pipeline_->lastStamp();
  state->step = pipeline_->steps();
  state->forward = forward_;
  state->laser = laser_;
  state->laser_stamp = laser_stamp_;
  state->downward = downward_;
  state->vo = vo_;
  if (forward_) state->forward_stamp = forward_->header.capture;
  if (downward_) state->downward_stamp = downward_->header.capture;
  state->snapshot = pipeline_->snapshot();
  state->published = std::chrono::steady_clock::now();
  last_publish_ = state->stamp;
  {
    const std::lock_guard lock(mutex_);
    counters_.dropped_frames = source.dropped_frames;
    counters_.queue_overflows = source.queue_overflows;
    state->catching_up = catching_up_;
    state->refusals = refusals_;
    state->refused_parameters = refused_parameters_;
    if (worker_.queue_capacity > 0) {
      if (queue_.size() >= worker_.queue_capacity) {
        queue_.pop_front();
        ++counters_.states_overflowed;
      }
    }
    state->counters = counters_;
  }
  StationStatePtr published = std::move(state);
  if (history_ != nullptr) history_->add(published);
  const std::lock_guard lock(mutex_);
  latest_ = published;
  if (worker_.queue_capacity > 0) queue_.push_back(published);
}

}  // namespace tankside::core
