#include "tankside/core/pipeline/simulated_trial_source.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tankside::core {

namespace {

bool isFrame(const SensorEvent& event) {
  return std::holds_alternative<ForwardFrame>(event) || std::holds_alternative<DownwardFrame>(event);
}

}  // namespace

SimulatedTrialSource::SimulatedTrialSource(Scenario scenario, SimOptions sim, SimulatedTrialSourceOptions options)
    : scenario_(std::move(scenario)), sim_(std::move(sim)), options_(options) {
  if (!(options_.speed > 0.0) || options_.speed > 100.0) {
    throw std::invalid_argument("simulated trial speed " + std::to_string(options_.speed) + " must be in (0, 100]");
  }
  if (options_.queue_capacity == 0) throw std::invalid_argument("simulated trial queue_capacity must be > 0");
  scenario_.check();
  sim_.check();
  if (options_.real_time) {
    thread_ = std::thread([this] { run(); });
  } else {
    trial_ = std::make_unique<SimulatedTrial>(scenario_, sim_);
  }
}

SimulatedTrialSource::~SimulatedTrialSource() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

SourceDescription SimulatedTrialSource::describe() const {
  SourceDescription d;
  d.kind = "simulation";
  d.name = scenario_.name;
  d.live = options_.real_time;
  d.seekable = false;
  d.first_stamp = Stamp();
  d.last_stamp = Stamp::fromSeconds(sim_.duration_s);
  d.initial_pose = scenario_.start;
  d.forward_camera = sim_.forward.camera();
  d.outline_m.push_back(scenario_.walls_m);
  d.outline_m.insert(d.outline_m.end(), scenario_.pillars_m.begin(), scenario_.pillars_m.end());
  return d;
}

int SimulatedTrialSource::lap() const {
  const std::lock_guard lock(mutex_);
  return lap_;
}

void SimulatedTrialSource::push(Queued item) {
  {
    const std::lock_guard lock(mutex_);
    if (!item.restart && isFrame(item.event)) {
      std::optional<SensorEvent>& mailbox =
          std::holds_alternative<ForwardFrame>(item.event) ? forward_mailbox_ : downward_mailbox_;
      if (mailbox) ++status_.dropped_frames;
      mailbox = std::move(item.event);
    } else {
      if (item.restart) {
        // Frames of the lap that ended are of no use to the next one.
        status_.dropped_frames += (forward_mailbox_ ? 1 : 0) + (downward_mailbox_ ? 1 : 0);
        forward_mailbox_.reset();
        downward_mailbox_.reset();
      } else if (queue_.size() >= options_.queue_capacity) {
        const auto oldest = std::find_if(queue_.begin(), queue_.end(), [](const Queued& q) { return !q.restart; });
        if (oldest != queue_.end()) {
          queue_.erase(oldest);
          ++status_.queue_overflows;
        }
      }
      queue_.push_back(std::move(item));
    }
  }
  wake_.notify_all();
}

void SimulatedTrialSource::run() {
  using Clock = std::chrono::steady_clock;
  SimOptions sim = sim_;
  try {
    for (int lap = 0;; ++lap) {
      if (lap > 0) {
        push({true, SensorEvent(PilotCommand{})});
        const std::lock_guard lock(mutex_);
        lap_ = lap;
      }
      SimulatedTrial trial(scenario_, sim);
      const auto wall_start = Clock::now();
      while (!trial.finished()) {
        {
          std::unique_lock lock(mutex_);
          if (wake_.wait_for(lock, std::chrono::milliseconds(5), [this] { return stop_; })) return;
        }
        const double elapsed_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
        const Stamp target = Stamp::fromSeconds(std::min(elapsed_s * options_.speed, trial.end().seconds()));
        // One event at a time up to the wall clock, so that a stop is heard between frames.
        // At the trial's end every event left goes out too: those captured at the very end
        // share now() with the target, and without them the lap would never finish.
        const bool at_end = target >= trial.end();
        while (trial.now() < target || (at_end && !trial.finished())) {
          {
            const std::lock_guard lock(mutex_);
            if (stop_) return;
          }
          auto e = trial.next();
          if (!e) break;
          push({false, std::move(e->event)});
        }
      }
      ++sim.seed;  // the next lap differs
    }
  } catch (const std::exception& e) {
    {
      const std::lock_guard lock(mutex_);
      status_.error = std::string("simulated trial stopped: ") + e.what();
    }
    wake_.notify_all();
  }
}

SourceItem SimulatedTrialSource::next(std::chrono::milliseconds timeout) {
  SourceItem item;
  if (!options_.real_time) {
    auto e = trial_->next();
    if (!e) {
      const std::lock_guard lock(mutex_);
      status_.ended = true;
      item.kind = SourceItem::Kind::kEnd;
      return item;
    }
    const std::lock_guard lock(mutex_);
    status_.time = headerOf(e->event).capture;
    item.kind = SourceItem::Kind::kEvent;
    item.event = std::move(e->event);
    return item;
  }
  std::unique_lock lock(mutex_);
  const auto waiting = [this] { return !queue_.empty() || forward_mailbox_ || downward_mailbox_; };
  wake_.wait_for(lock, timeout, [&] { return waiting() || interrupted_ || stop_ || !status_.error.empty(); });
  interrupted_ = false;
  if (!waiting()) return item;
  // A lap's end goes out in its place; until it has, the mailboxes hold the next lap's frames.
  const bool restart_waiting =
      std::any_of(queue_.begin(), queue_.end(), [](const Queued& q) { return q.restart; });
  std::optional<SensorEvent>* earliest = nullptr;
  std::optional<Stamp> earliest_t;
  if (!queue_.empty() && !queue_.front().restart) earliest_t = headerOf(queue_.front().event).capture;
  if (!restart_waiting) {
    for (std::optional<SensorEvent>* mailbox : {&forward_mailbox_, &downward_mailbox_}) {
      if (!*mailbox) continue;
      const Stamp t = headerOf(**mailbox).capture;
      if (!earliest_t || t < *earliest_t) {
        earliest_t = t;
        earliest = mailbox;
      }
    }
  }
  if (earliest != nullptr) {
    item.event = std::move(**earliest);
    earliest->reset();
  } else {
    Queued q = std::move(queue_.front());
    queue_.pop_front();
    if (q.restart) {
      item.kind = SourceItem::Kind::kRestart;
      item.restart_pose = scenario_.start;
      return item;
    }
    item.event = std::move(q.event);
  }
  status_.time = headerOf(*item.event).capture;
  item.kind = SourceItem::Kind::kEvent;
  return item;
}

SourceStatus SimulatedTrialSource::status() const {
  const std::lock_guard lock(mutex_);
  SourceStatus s = status_;
  s.rate = options_.speed;
  return s;
}

void SimulatedTrialSource::interrupt() {
  {
    const std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  wake_.notify_all();
}

}  // namespace tankside::core
