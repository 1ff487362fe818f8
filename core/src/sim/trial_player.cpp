#include "tankside/core/sim/trial_player.h"

#include <chrono>
#include <stdexcept>

#include "tankside/core/sim/simulated_trial.h"

namespace tankside::core {

TrialPlayer::TrialPlayer(Scenario scenario, SimOptions options, double speed)
    : scenario_(std::move(scenario)), options_(std::move(options)), speed_(speed) {
  if (!(speed_ > 0.0)) throw std::invalid_argument("trial speed " + std::to_string(speed_) + " must be > 0");
  scenario_.check();
  options_.check();
}

TrialPlayer::~TrialPlayer() { stop(); }

void TrialPlayer::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void TrialPlayer::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

TrialView TrialPlayer::take() {
  std::lock_guard lock(mutex_);
  TrialView view = std::move(pending_);
  pending_ = TrialView{};
  pending_.truth = view.truth;
  pending_.heading_rad = view.heading_rad;
  pending_.sim_time_s = view.sim_time_s;
  pending_.dropped_frames = view.dropped_frames;
  pending_.lap = view.lap;
  pending_.error = view.error;
  return view;
}

void TrialPlayer::deliver(const SensorEvent& event) {
  std::lock_guard lock(mutex_);
  pending_.sim_time_s = headerOf(event).capture.seconds();
  if (const auto* f = std::get_if<ForwardFrame>(&event)) {
    if (pending_.forward) ++pending_.dropped_frames;
    pending_.forward = *f;
  } else if (const auto* d = std::get_if<DownwardFrame>(&event)) {
    if (pending_.downward) ++pending_.dropped_frames;
    pending_.downward = *d;
  } else if (const auto* t = std::get_if<GroundTruthPose>(&event)) {
    pending_.truth = t->world_from_body;
    // 10 Hz is plenty for a drawn track.
    if (t->header.sequence % 10 == 0) pending_.new_track_m.push_back(t->world_from_body.translation());
  } else if (const auto* h = std::get_if<HeadingMeasurement>(&event)) {
    pending_.heading_rad = h->heading_rad;
  }
}

void TrialPlayer::run() {
  using Clock = std::chrono::steady_clock;
  SimOptions options = options_;
  try {
    for (int lap = 0; !stop_; ++lap) {
      if (lap > 0 && lap_sink_) lap_sink_(lap, scenario_.start);
      SimulatedTrial trial(scenario_, options);
      const auto wall_start = Clock::now();
      while (!stop_ && !trial.finished()) {
        const double elapsed_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
        const Stamp target = Stamp::fromSeconds(std::min(elapsed_s * speed_, trial.end().seconds()));
        for (const TrialEvent& e : trial.runUntil(target)) {
          deliver(e.event);
          if (event_sink_) event_sink_(e.event);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      ++options.seed;  // the next lap differs
      std::lock_guard lock(mutex_);
      ++pending_.lap;
    }
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    pending_.error = e.what();
  }
}

}  // namespace tankside::core
