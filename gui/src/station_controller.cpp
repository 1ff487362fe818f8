#include "station_controller.h"

#include <algorithm>
#include <chrono>

#include "camera_view.h"
#include "image_conversion.h"
#include "laser_overlay.h"
#include "map_view.h"
#include "responsiveness_probe.h"
#include "timeline.h"
#include "tankside/core/pipeline/mission_log_source.h"
#include "tankside/net/endpoint.h"
#include "tankside/net/vehicle_link_source.h"
#include "tankside/core/pipeline/simulated_trial_source.h"
#include "tankside/core/sim/forward_camera_renderer.h"

namespace tankside::gui {

namespace {

constexpr int kTickMs = 33;          // about 30 Hz: the cameras' rate
constexpr double kTrackSpacingM = 0.01;  // a drawn track point every centimetre

std::vector<Eigen::Vector2d> spaced(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& p : points) {
    if (out.empty() || (out.back() - p).norm() >= kTrackSpacingM) out.push_back(p);
  }
  if (!points.empty() && (out.back() - points.back()).norm() > 0.0) out.push_back(points.back());
  return out;
}

}  // namespace

StationController::StationController(core::ParameterRegistry& registry, core::Logger& logger, StationViews views,
                                     QObject* parent)
    : QObject(parent), registry_(registry), logger_(logger), views_(views), probe_(new ResponsivenessProbe(this)) {
  tick_timer_.setInterval(kTickMs);
  connect(&tick_timer_, &QTimer::timeout, this, &StationController::tick);
  history_ = std::make_unique<core::StateHistory>();
  if (views_.timeline != nullptr) {
    Timeline* t = views_.timeline;
    connect(t, &Timeline::playToggled, this, &StationController::togglePlay);
    connect(t, &Timeline::stepRequested, this, &StationController::stepFrame);
    connect(t, &Timeline::rateChanged, this, &StationController::setRate);
    connect(t, &Timeline::scrubbed, this, &StationController::scrub);
    connect(t, &Timeline::seekRequested, this, &StationController::seek);
    connect(t, &Timeline::loopChanged, this, &StationController::setLoop);
    connect(t, &Timeline::liveRequested, this, &StationController::followNewest);
  }
  tick_timer_.start();
}

StationController::~StationController() { stop(); }

void StationController::stop() {
  worker_.reset();  // it pulls from the source: it goes first
  source_.reset();
}

QString StationController::openSimulation(const core::Scenario& scenario, const core::SimOptions& options,
                                          double speed) {
  std::unique_ptr<core::EventSource> source;
  try {
    core::SimulatedTrialSourceOptions real_time;
    real_time.speed = speed;
    source = std::make_unique<core::SimulatedTrialSource>(scenario, options, real_time);
  } catch (const std::exception& e) {
    return QStringLiteral("no simulated trial: %1").arg(QString::fromStdString(e.what()));
  }
  try {
    start(std::move(source), scenario.start);
  } catch (const std::exception& e) {
    return QStringLiteral("the pipeline cannot run with these parameters: %1").arg(QString::fromStdString(e.what()));
  }
  logger_.info("station", "simulated trial '" + scenario.name + "' started (no vehicle given)");
  return {};
}

QString StationController::openLog(const QString& path) {
  std::unique_ptr<core::MissionLogSource> log;
  try {
    log = core::MissionLogSource::open(path.toStdString());
  } catch (const std::exception& e) {
    return QStringLiteral("cannot open %1: %2; the station carries on with what it was showing")
        .arg(path, QString::fromStdString(e.what()));
  }
  const std::vector<std::string> index_problems = log->indexProblems();
  const core::Pose2 start = log->describe().initial_pose.value_or(core::Pose2());
  try {
    this->start(std::move(log), start);
  } catch (const std::exception& e) {
    return QStringLiteral("the pipeline cannot run with these parameters: %1").arg(QString::fromStdString(e.what()));
  }
  logger_.info("station", "playing " + path.toStdString());
  if (!index_problems.empty()) {
    QString text = QStringLiteral("%1: %2 problem(s) in the file, playing what could be read; first: %3")
                       .arg(path)
                       .arg(index_problems.size())
                       .arg(QString::fromStdString(index_problems.front()));
    for (const std::string& p : index_problems) logger_.warning("log", path.toStdString() + ": " + p);
    emit problem(text);
  }
  return {};
}

QString StationController::openVehicle(const QString& endpoint) {
  std::unique_ptr<net::VehicleLinkSource> link;
  try {
    net::VehicleLinkOptions options;
    options.vehicle = net::parseEndpoint(endpoint.toStdString(), "127.0.0.1");
    link = std::make_unique<net::VehicleLinkSource>(options);
  } catch (const std::exception& e) {
    return QStringLiteral("cannot connect to %1: %2; the station carries on with what it was showing")
        .arg(endpoint, QString::fromStdString(e.what()));
  }
  const core::Pose2 start = link->describe().initial_pose.value_or(core::Pose2());
  try {
    this->start(std::move(link), start);
  } catch (const std::exception& e) {
    return QStringLiteral("the pipeline cannot run with these parameters: %1").arg(QString::fromStdString(e.what()));
  }
  logger_.info("station", "watching the vehicle at " + endpoint.toStdString());
  return {};
}

void StationController::closeSource() {
  stop();
  history_ = std::make_unique<core::StateHistory>();
  description_ = {};
  shown_.reset();
}

void StationController::start(std::unique_ptr<core::EventSource> source, const core::Pose2& start) {
  const core::SourceDescription description = source->describe();
  const core::CameraModel camera = description.forward_camera.value_or(core::ForwardCameraOptions().camera());
  core::SensorPipelineOptions options = core::sensorPipelineOptionsFrom(*registry_.snapshot());
  options.perception.forward_camera = camera;
  auto history = std::make_unique<core::StateHistory>();
  auto worker =
      std::make_unique<core::PipelineWorker>(*source, options, start, core::PipelineWorkerOptions{}, &registry_, history.get());
  stop();
  source_ = std::move(source);
  history_ = std::move(history);
  worker_ = std::move(worker);
  description_ = description;
  forward_camera_ = camera;
  paused_ = false;
  following_ = true;
  cursor_ = description.first_stamp.value_or(core::Stamp());
  shown_.reset();
  drawn_forward_.reset();
  drawn_downward_.reset();
  drawn_history_revision_ = 0;
  problems_reported_ = 0;
  refusals_reported_.clear();
  refusals_emitted_.reset();
  error_reported_ = false;
  if (views_.map != nullptr) {
    views_.map->clearEstimate();
    views_.map->setTrack({});
    views_.map->setTank(description.outline_m);
  }
  if (views_.forward != nullptr) views_.forward->clearFrame();
  if (views_.downward != nullptr) views_.downward->clearFrame();
  if (views_.timeline != nullptr) {
    views_.timeline->setLive(description.live);
    views_.timeline->setLoop(std::nullopt);
    views_.timeline->setSpan(description.first_stamp, description.live ? std::nullopt : description.last_stamp);
    views_.timeline->setPlaying(true);
  }
  worker_->start();
  probe_->reset();
  emit sourceChanged(QString::fromStdString(description.name));
}

const core::SensorPipeline* StationController::stopPipeline() {
  if (!worker_) return nullptr;
  worker_->stop();
  return &worker_->pipeline();
}

void StationController::togglePlay() { setPaused(!paused_); }

void StationController::setPaused(bool paused) {
  if (!source_) return;
  paused_ = paused;
  if (description_.live) {
    following_ = !paused;
  } else {
    source_->setPaused(paused);
    if (!paused) following_ = true;
  }
  if (views_.timeline != nullptr) views_.timeline->setPlaying(!paused);
}

void StationController::stepFrame() {
  if (!source_ || description_.live) return;
  setPaused(true);
  following_ = true;
  worker_->stepFrame();
}

void StationController::setRate(double rate) {
  if (source_) source_->setRate(rate);
}

void StationController::seek(core::Stamp t) {
  if (!source_) return;
  cursor_ = t;
  if (description_.seekable) {
    worker_->seek(t);
    following_ = false;  // until the re-run reaches t
  } else {
    following_ = false;
  }
}

void StationController::scrub(core::Stamp t) {
  cursor_ = t;
  following_ = false;
}

void StationController::followNewest() {
  following_ = true;
  if (description_.live) paused_ = false;
  if (views_.timeline != nullptr) views_.timeline->setPlaying(!paused_);
}

void StationController::setLoop(std::optional<std::pair<core::Stamp, core::Stamp>> loop) {
  if (worker_) worker_->setLoop(loop);
}

QString StationController::sourceSummary() const {
  if (!source_) return tr("no vehicle connected");
  const core::SourceStatus status = source_->status();
  const QString name = QString::fromStdString(description_.name);
  const QString t = QString::number(cursor_.seconds(), 'f', 2);
  if (description_.kind == "simulation") {
    return tr("simulated trial '%1', t = %2 s, %3 frames dropped").arg(name, t).arg(status.dropped_frames);
  }
  QString text = tr("%1, t = %2 s, %3x").arg(name, t).arg(status.rate);
  if (paused_) text += tr(", paused");
  if (status.lagging) text += tr(", lagging: the pipeline is slower than the rate asked for");
  if (status.ended) text += tr(", at the end");
  return text;
}

void StationController::tick() {
  if (!worker_) return;
  const std::string error = worker_->error();
  if (!error.empty() && !error_reported_) {
    error_reported_ = true;
    logger_.error("pipeline", error);
    emit problem(QString::fromStdString(error));
  }
  const core::SourceStatus status = source_->status();
  if (!status.error.empty() && !error_reported_) {
    error_reported_ = true;
    logger_.error("source", status.error);
    emit problem(QString::fromStdString(status.error));
  }
  for (; problems_reported_ < status.problems.size(); ++problems_reported_) {
    const std::string& p = status.problems[problems_reported_];
    logger_.warning("log", description_.name + ": " + p);
    emit problem(QString::fromStdString(description_.name + ": " + p + " (skipped; the rest plays on)"));
  }
  const bool catching_up = worker_->catchingUp();
  if (!following_ && !paused_ && !catching_up && !(views_.timeline != nullptr && views_.timeline->isDragging()) &&
      !description_.live) {
    following_ = true;  // a seek while playing has reached its target
  }
  core::StationStatePtr state;
  if (following_) {
    state = worker_->latest();
    if (state) cursor_ = state->stamp;
  } else {
    state = history_->at(cursor_);
  }
  if (state && (state != shown_ || history_->revision() != drawn_history_revision_)) draw(state);
  if (following_ && state && !paused_ && !status.ended && !catching_up) {
    probe_->recordDrawnAge(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - state->published).count());
  }
  const bool expecting_frames = description_.live ? following_ : (!paused_ && !status.ended && following_);
  if (views_.forward != nullptr) views_.forward->setExpectingFrames(expecting_frames);
  if (views_.downward != nullptr) views_.downward->setExpectingFrames(expecting_frames);
  if (state) {
    for (const auto& [module, reason] : state->refusals) {
      if (refusals_reported_[module] == reason) continue;
      refusals_reported_[module] = reason;
      logger_.warning("params", module + ": " + reason);
      emit problem(QString::fromStdString(module + ": " + reason));
    }
    for (auto it = refusals_reported_.begin(); it != refusals_reported_.end();) {
      it = state->refusals.count(it->first) == 0 ? refusals_reported_.erase(it) : std::next(it);
    }
    if (refusals_emitted_ != state->refusals) {
      refusals_emitted_ = state->refusals;
      emit refusalsChanged(state->refused_parameters, state->refusals);
    }
  }
  if (views_.timeline != nullptr) {
    Timeline* t = views_.timeline;
    if (description_.live) t->setSpan(history_->firstStamp(), history_->lastStamp());
    t->setProcessed(history_->lastStamp());
    t->setCursor(cursor_);
    QString text;
    if (catching_up) {
      text = tr("re-running to %1 s").arg(cursor_.seconds(), 0, 'f', 2);
      if (const auto last = history_->lastStamp()) text += tr(" (at %1 s)").arg(last->seconds(), 0, 'f', 2);
    } else if (status.lagging) {
      text = tr("lagging: the replay runs slower than %1x").arg(status.rate);
    } else if (!following_ && !description_.live && !state) {
      text = tr("nothing processed here yet");
    }
    t->setStatusText(text);
  }
  emit summaryChanged(sourceSummary());
}

void StationController::draw(const core::StationStatePtr& state) {
  shown_ = state;
  drawn_history_revision_ = history_->revision();
  if (views_.forward != nullptr) {
    if (state->forward != drawn_forward_) {
      drawn_forward_ = state->forward;
      if (state->forward) {
        views_.forward->setFrame(toQImage(state->forward->image_bgr), state->forward->header.capture);
      } else {
        views_.forward->clearFrame(tr("picture not kept at this time: release the timeline to re-run here"));
      }
    }
    views_.forward->setOverlay(state->laser ? laserOverlay(*state->laser, forward_camera_) : std::vector<OverlayMark>{},
                               state->laser_stamp);
  }
  if (views_.downward != nullptr && state->downward != drawn_downward_) {
    drawn_downward_ = state->downward;
    if (state->downward) {
      views_.downward->setFrame(toQImage(state->downward->image), state->downward->header.capture);
    } else {
      views_.downward->clearFrame(tr("picture not kept at this time: release the timeline to re-run here"));
    }
  }
  if (views_.map != nullptr && state->snapshot) {
    const core::Snapshot& snapshot = *state->snapshot;
    views_.map->setEstimate(snapshot);
    const std::vector<core::StateHistory::TrackPoint> track = history_->track(state->stamp);
    std::vector<Eigen::Vector2d> estimated;
    std::vector<Eigen::Vector2d> truth;
    estimated.reserve(track.size());
    for (const auto& p : track) {
      estimated.push_back(p.estimate.translation());
      if (p.truth) truth.push_back(p.truth->translation());
    }
    views_.map->setEstimatedTrack(spaced(estimated));
    views_.map->setTrack(spaced(truth));
    if (snapshot.truth) views_.map->setVehiclePose(*snapshot.truth);
  }
}

}  // namespace tankside::gui
