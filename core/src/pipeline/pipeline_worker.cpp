#include "tankside/core/pipeline/pipeline_worker.h"

#include <chrono>
#include <optional>

#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::core {

PipelineWorker::PipelineWorker(const ParameterRegistry& registry, const CameraModel& forward_camera,
                               const Pose2& start)
    : registry_(registry), forward_camera_(forward_camera), start_(start) {
  optionsNow();  // refuses bad values now rather than on the thread
}

PipelineWorker::~PipelineWorker() { stop(); }

SensorPipelineOptions PipelineWorker::optionsNow() const {
  SensorPipelineOptions options = sensorPipelineOptionsFrom(registry_);
  options.perception.forward_camera = forward_camera_;
  options.dead_reckoning_beside = true;  // the station draws it beside the estimate
  return options;
}

void PipelineWorker::start() {
  if (thread_.joinable()) return;
  {
    const std::lock_guard lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this] { run(); });
}

void PipelineWorker::stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PipelineWorker::submit(const SensorEvent& event) {
  {
    const std::lock_guard lock(mutex_);
    const bool forward = std::holds_alternative<ForwardFrame>(event);
    const bool downward = std::holds_alternative<DownwardFrame>(event);
    if (forward || downward) {
      for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        if (it->restart) continue;
        if ((forward && std::holds_alternative<ForwardFrame>(it->event)) ||
            (downward && std::holds_alternative<DownwardFrame>(it->event))) {
          queue_.erase(it);
          ++dropped_frames_;
          break;
        }
      }
    }
    queue_.push_back({false, Pose2(), event});
  }
  wake_.notify_one();
}

void PipelineWorker::restart(const Pose2& start) {
  {
    const std::lock_guard lock(mutex_);
    queue_.push_back({true, start, SensorEvent(PilotCommand{})});
  }
  wake_.notify_one();
}

PipelineOutput PipelineWorker::latest() const {
  const std::lock_guard lock(mutex_);
  PipelineOutput out = output_;
  out.dropped_frames = dropped_frames_;
  return out;
}

void PipelineWorker::waitUntilIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return (queue_.empty() && !busy_) || stop_ || !output_.error.empty(); });
}

void PipelineWorker::publish(const SensorPipeline& pipeline) {
  SnapshotPtr snapshot = pipeline.snapshot();
  std::shared_ptr<const LaserScan> laser;
  if (pipeline.perception().lastLaserScan()) {
    laser = std::make_shared<const LaserScan>(*pipeline.perception().lastLaserScan());
  }
  auto vo = std::make_shared<const VoFrameResult>(pipeline.perception().visualOdometry().lastResult());
  const std::lock_guard lock(mutex_);
  output_.snapshot = std::move(snapshot);
  output_.laser = std::move(laser);
  output_.vo = std::move(vo);
}

void PipelineWorker::run() {
  using Clock = std::chrono::steady_clock;
  std::optional<SensorPipeline> pipeline;
  std::uint64_t revision = 0;
  auto last_publish = Clock::now();
  // The registry accepts each value alone; a set that does not fit together (min_depth_m
  // above max_depth_m) is refused here, published, and the last good set stays in force.
  SensorPipelineOptions current;
  auto refresh = [&]() {
    revision = registry_.revision();
    try {
      current = optionsNow();
      return true;
    } catch (const std::invalid_argument& e) {
      const std::lock_guard lock(mutex_);
      output_.refused_settings = std::string(e.what()) + "; the previous settings stay in force";
      return false;
    }
  };
  try {
    current = optionsNow();
    revision = registry_.revision();
    pipeline.emplace(current, start_);
    while (true) {
      Item item;
      {
        std::unique_lock lock(mutex_);
        busy_ = false;
        idle_.notify_all();
        wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (stop_) return;
        item = std::move(queue_.front());
        queue_.pop_front();
        busy_ = true;
      }
      if (item.restart) {
        refresh();
        pipeline.emplace(current, item.start);
        {
          const std::lock_guard lock(mutex_);
          ++output_.restarts;
        }
        publish(*pipeline);
        continue;
      }
      const bool frame = std::holds_alternative<ForwardFrame>(item.event) ||
                         std::holds_alternative<DownwardFrame>(item.event);
      if (frame && registry_.revision() != revision && refresh()) pipeline->setPerceptionOptions(current.perception);
      pipeline->process(item.event);
      const auto now = Clock::now();
      if (std::holds_alternative<ForwardFrame>(item.event) || now - last_publish > std::chrono::milliseconds(50)) {
        publish(*pipeline);
        last_publish = now;
      }
    }
  } catch (const std::exception& e) {
    const std::lock_guard lock(mutex_);
    output_.error = e.what();
    busy_ = false;
    idle_.notify_all();
  }
}

}  // namespace tankside::core
