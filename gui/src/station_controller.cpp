#include "station_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>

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
// Playing past what was run carries the run on this far ahead of the cursor.
constexpr std::int64_t kPlayAheadNs = 2'000'000'000;
constexpr double kLogPictureWindowS = 0.5;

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
    connect(t, &Timeline::runToEndRequested, this, &StationController::runToEnd);
    connect(t, &Timeline::cancelRunRequested, this, &StationController::cancelRun);
    connect(t, &Timeline::rerunRequested, this, &StationController::rerun);
  }
  tick_timer_.start();
}

StationController::~StationController() { stop(); }

void StationController::stop() {
  worker_.reset();  // it pulls from the source: it goes first
  source_.reset();
  recall_.reset();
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
  dropLink();
  logger_.info("station", "simulated trial '" + scenario.name + "' started (no vehicle given)");
  return {};
}

QString StationController::openLog(const QString& path) {
  std::unique_ptr<core::MissionLogSource> log;
  std::unique_ptr<core::PictureRecall> recall;
  try {
    // Held: the worker runs it only as far as asked (the pre-run, a seek past what was run).
    core::MissionLogSourceOptions options;
    options.start_paused = true;
    log = core::MissionLogSource::open(path.toStdString(), options);
    if (log->isMissionLog()) recall = std::make_unique<core::PictureRecall>(path.toStdString());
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
  dropLink();
  recall_ = std::move(recall);
  runToEnd();
  logger_.info("station", "playing " + path.toStdString() + " (the pipeline runs over the whole log first)");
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
  std::unique_ptr<net::VehicleLink> link;
  std::unique_ptr<net::VehicleLinkSource> source;
  try {
    net::VehicleLinkOptions options;
    options.vehicle = net::parseEndpoint(endpoint.toStdString(), "127.0.0.1");
    link = std::make_unique<net::VehicleLink>(options);
    if (link_tap_) link->setRawTap(link_tap_);
    link->start();
    source = std::make_unique<net::VehicleLinkSource>(*link);
  } catch (const std::exception& e) {
    return QStringLiteral("cannot connect to %1: %2; the station carries on with what it was showing")
        .arg(endpoint, QString::fromStdString(e.what()));
  }
  closeSource();
  link_ = std::move(link);
  pending_link_ = std::move(source);
  described_at_ns_ = 0;
  const QString waiting = tr("waiting for the vehicle at %1").arg(endpoint);
  if (views_.map != nullptr) views_.map->setTank({});
  if (views_.forward != nullptr) views_.forward->clearFrame(waiting);
  if (views_.downward != nullptr) views_.downward->clearFrame(waiting);
  logger_.info("station", "connecting to the vehicle at " + endpoint.toStdString());
  emit vehicleLinkChanged();
  emit sourceChanged(endpoint);
  emit summaryChanged(waiting);
  return {};
}

void StationController::startPendingLink() {
  // The description comes first; its calibrations follow within moments. A vehicle that
  // sends no forward calibration within a second gets the default camera, said in the log.
  constexpr std::int64_t kCalibrationWaitNs = 1'000'000'000;
  if (!link_->description()) {
    emit summaryChanged(tr("waiting for the vehicle at %1").arg(QString::fromStdString(link_->health().endpoint)));
    return;
  }
  const std::int64_t now = net::VehicleLink::nowNs();
  if (described_at_ns_ == 0) described_at_ns_ = now;
  if (!link_->calibration(true) && now - described_at_ns_ < kCalibrationWaitNs) return;
  std::unique_ptr<net::VehicleLinkSource> source = std::move(pending_link_);
  const core::SourceDescription d = source->describe();
  if (!d.forward_camera) {
    logger_.warning("link", d.name + " sent no usable forward camera calibration: the rangefinder uses the default camera");
  }
  if (d.outline_m.empty()) {
    logger_.warning("link", d.name + " describes no tank outline: the map shows none (the tank is unknown)");
  }
  link_restarts_drawn_ = link_->vehicleRestarts();
  try {
    start(std::move(source), d.initial_pose.value_or(core::Pose2()));
  } catch (const std::exception& e) {
    const std::string why = std::string("the pipeline cannot run with these parameters: ") + e.what();
    logger_.error("station", why);
    emit problem(QString::fromStdString(why));
    return;
  }
  logger_.info("station", "watching " + d.name);
}

void StationController::dropLink() {
  const bool had = link_ != nullptr;
  pending_link_.reset();  // reads the link: goes first
  link_.reset();
  if (had) emit vehicleLinkChanged();
}

void StationController::closeSource() {
  stop();
  dropLink();
  history_ = std::make_unique<core::StateHistory>();
  description_ = {};
  shown_.reset();
}

void StationController::start(std::unique_ptr<core::EventSource> source, const core::Pose2& start) {
  const core::SourceDescription description = source->describe();
  const core::CameraModel camera = description.forward_camera.value_or(core::ForwardCameraOptions().camera());
  core::SensorPipelineOptions options = core::sensorPipelineOptionsFrom(*registry_.snapshot());
  options.perception.forward_camera = camera;
  core::StateHistoryOptions history_options;
  // A log's pictures are read back from it when wanted: the history keeps only the newest.
  if (description.kind == "mission_log") history_options.picture_window_s = kLogPictureWindowS;
  auto history = std::make_unique<core::StateHistory>(history_options);
  core::PipelineWorkerOptions worker_options;
  // A replay keeps every state it ran: a seek back is a lookup, so it needs no checkpoint.
  if (!description.live) worker_options.checkpoint_interval_s = 0.0;
  // Dead reckoning beside the filter on the same perception, for the map's comparison track
  // and the review plots (Snapshot::dead_reckoning); the filter's own numbers do not change.
  if (options.slam.filter != "deadreckon") {
    core::SlamRunOptions dead_reckoning = options.slam;
    dead_reckoning.filter = "deadreckon";
    options.more_filters.push_back(dead_reckoning);
  }
  auto worker =
      std::make_unique<core::PipelineWorker>(*source, options, start, worker_options, &registry_, history.get());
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
  rate_ = 1.0;
  loop_.reset();
  run_shown_ = false;
  waiting_for_run_ = false;
  step_waiting_ = false;
  recall_wanted_ = {};
  recalled_.reset();
  recalled_new_ = false;
  content_framed_until_.reset();
  content_framed_final_ = false;
  anchorPlayback();
  if (views_.map != nullptr) {
    views_.map->setContentExtent(std::nullopt);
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
    views_.timeline->setRunProgress(std::nullopt, {});
    views_.timeline->setRunControls(!description.live && description.seekable, false);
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

void StationController::anchorPlayback() {
  anchor_wall_ = std::chrono::steady_clock::now();
  anchor_stamp_ = cursor_;
}

void StationController::setPaused(bool paused) {
  if (!source_) return;
  paused_ = paused;
  if (description_.live) {
    following_ = !paused;
  } else {
    following_ = false;  // a replay's cursor is the playback's, through the history
    anchorPlayback();
  }
  if (views_.timeline != nullptr) views_.timeline->setPlaying(!paused);
}

void StationController::stepFrame() {
  if (!source_ || description_.live) return;
  setPaused(true);
  if (const core::StationStatePtr next = history_->after(cursor_)) {
    cursor_ = next->stamp;
  } else if (!worker_->runProgress().running) {
    step_waiting_ = true;  // past what was run: the worker steps one frame further
    worker_->stepFrame();
  }
  anchorPlayback();
}

void StationController::setRate(double rate) {
  if (!source_) return;
  rate_ = std::clamp(rate, core::MissionLogSource::kMinRate, core::MissionLogSource::kMaxRate);
  anchorPlayback();
  source_->setRate(rate);
}

void StationController::seek(core::Stamp t) {
  if (!source_) return;
  cursor_ = t;
  following_ = false;
  anchorPlayback();
  if (description_.live || !description_.seekable) return;
  // What was run is looked up; past it, the run carries on to `t` (unless it is on its way).
  const std::optional<core::Stamp> processed = history_->lastStamp();
  const core::PipelineWorker::RunProgress run = worker_->runProgress();
  if ((!processed || *processed < t) && !(run.running && run.to >= t)) {
    worker_->runTo(t);
    run_shown_ = true;
  }
}

void StationController::scrub(core::Stamp t) {
  cursor_ = t;
  following_ = false;
  anchorPlayback();
}

void StationController::runToEnd() {
  if (!worker_ || description_.live || !description_.seekable) return;
  worker_->runTo();
  run_shown_ = true;
}

void StationController::cancelRun() {
  if (!worker_) return;
  worker_->cancelRun();
  run_shown_ = false;
  waiting_for_run_ = false;
}

void StationController::rerun() {
  if (!worker_ || description_.live || !description_.seekable) return;
  emit rerunStarted();
  // Without checkpoints the seek starts afresh from the log's start, with the parameters in
  // force; the history is emptied and filled again by the run.
  worker_->seek(description_.first_stamp.value_or(core::Stamp()));
  worker_->runTo();
  run_shown_ = true;
  recalled_.reset();
  recall_wanted_ = {};
}

void StationController::followNewest() {
  following_ = true;
  if (description_.live) paused_ = false;
  if (views_.timeline != nullptr) views_.timeline->setPlaying(!paused_);
}

void StationController::setLoop(std::optional<std::pair<core::Stamp, core::Stamp>> loop) {
  loop_ = loop;  // a replay loops its playback through the history; live sources do not loop
}

QString StationController::sourceSummary() const {
  if (!source_) return tr("no vehicle connected");
  const core::SourceStatus status = source_->status();
  const QString name = QString::fromStdString(description_.name);
  const QString t = QString::number(cursor_.seconds(), 'f', 2);
  if (description_.kind == "simulation") {
    return tr("simulated trial '%1', t = %2 s, %3 frames dropped").arg(name, t).arg(status.dropped_frames);
  }
  if (description_.kind == "vehicle_link") {
    // The vehicle stamps with its wall clock: the time since the first state is what reads.
    const core::Stamp first = history_->firstStamp().value_or(cursor_);
    QString text = tr("vehicle %1, %2 s watched, %3 frames dropped")
                       .arg(name, QString::number(static_cast<double>(cursor_ - first) * 1e-9, 'f', 1))
                       .arg(status.dropped_frames);
    if (!status.error.empty()) text += ", " + QString::fromStdString(status.error);
    return text;
  }
  QString text = tr("%1, t = %2 s, %3x").arg(name, t).arg(status.rate);
  if (paused_) text += tr(", paused");
  if (status.lagging) text += tr(", lagging: the pipeline is slower than the rate asked for");
  if (status.ended) text += tr(", at the end");
  return text;
}

void StationController::tick() {
  if (pending_link_) startPendingLink();
  if (!worker_) return;
  if (link_ && link_->vehicleRestarts() != link_restarts_drawn_) {
    // A vehicle that restarted may describe another tank.
    link_restarts_drawn_ = link_->vehicleRestarts();
    description_.outline_m = source_->describe().outline_m;
    if (views_.map != nullptr) views_.map->setTank(description_.outline_m);
  }
  const std::string error = worker_->error();
  if (!error.empty() && !error_reported_) {
    error_reported_ = true;
    logger_.error("pipeline", error);
    emit problem(QString::fromStdString(error));
  }
  const core::SourceStatus status = source_->status();
  // A live link's state (waiting, lost) and its malformed messages are shown by the link's
  // own banner and health panel, which clear when the link recovers.
  if (!status.error.empty() && !error_reported_ && !link_) {
    error_reported_ = true;
    logger_.error("source", status.error);
    emit problem(QString::fromStdString(status.error));
  }
  for (; !link_ && problems_reported_ < status.problems.size(); ++problems_reported_) {
    const std::string& p = status.problems[problems_reported_];
    logger_.warning("log", description_.name + ": " + p);
    emit problem(QString::fromStdString(description_.name + ": " + p + " (skipped; the rest plays on)"));
  }
  if (recall_) {
    if (std::optional<core::RecalledPictures> r = recall_->take()) {
      for (const std::string& p : r->problems) logger_.warning("log", p);
      if (r->request == recall_wanted_) {
        recalled_ = std::move(r);
        recalled_new_ = true;
      }
    }
  }
  const bool catching_up = worker_->catchingUp();
  if (!description_.live) tickReplay(status);
  core::StationStatePtr state;
  if (following_) {
    state = worker_->latest();
    if (state) cursor_ = state->stamp;
  } else {
    state = history_->at(cursor_);
  }
  if (state && (state != shown_ || recalled_new_ || history_->revision() != drawn_history_revision_)) draw(state);
  if (!description_.live && description_.outline_m.empty()) {
    frameContent(status.ended && !worker_->runProgress().running && !catching_up);
  }
  if (description_.live && following_ && state && !paused_ && !status.ended && !catching_up) {
    probe_->recordDrawnAge(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - state->published).count());
  }
  const bool expecting_frames = description_.live && following_;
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
    if (description_.live) {
      if (!following_ && !state) text = tr("nothing kept here");
    } else if (waiting_for_run_) {
      text = tr("waiting for the pipeline: it runs slower than %1x here").arg(rate_);
    } else if (!state || (history_->lastStamp() && *history_->lastStamp() < cursor_ && !status.ended)) {
      text = tr("not run up to here yet");
    }
    t->setStatusText(text);
    const core::PipelineWorker::RunProgress run = worker_->runProgress();
    if (!description_.live && run_shown_ && run.running) {
      t->setRunProgress(run.fraction(), tr("running the pipeline: %1 of %2 s")
                                            .arg(run.at.seconds(), 0, 'f', 1)
                                            .arg(run.to.seconds(), 0, 'f', 1));
    } else {
      if (!run.running) run_shown_ = false;
      t->setRunProgress(std::nullopt, {});
    }
    t->setRunControls(!description_.live && description_.seekable, !description_.live && !run.running && !status.ended);
  }
  emit summaryChanged(sourceSummary());
}

void StationController::tickReplay(const core::SourceStatus& status) {
  following_ = false;
  const std::optional<core::Stamp> processed = history_->lastStamp();
  const core::PipelineWorker::RunProgress run = worker_->runProgress();
  if (step_waiting_) {
    if (const core::StationStatePtr next = history_->after(cursor_)) {
      cursor_ = next->stamp;
      step_waiting_ = false;
      anchorPlayback();
    }
  }
  waiting_for_run_ = false;
  const bool dragging = views_.timeline != nullptr && views_.timeline->isDragging();
  if (paused_ || dragging) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - anchor_wall_).count();
  core::Stamp t = anchor_stamp_ + static_cast<std::int64_t>(std::llround(elapsed_s * rate_ * 1e9));
  if (loop_ && t > loop_->second) {
    t = loop_->first;
    cursor_ = t;
    anchorPlayback();
    return;
  }
  if (processed && t <= *processed) {
    cursor_ = t;
    return;
  }
  if (status.ended && !run.running) {
    // The end of the log: the replay stops there.
    if (processed) cursor_ = *processed;
    setPaused(true);
    return;
  }
  // Ahead of what was run: wait there for the run (carrying it on when it was stopped).
  waiting_for_run_ = true;
  if (processed) cursor_ = std::max(cursor_, *processed);
  anchorPlayback();
  if (!run.running) worker_->runTo(t + kPlayAheadNs);
}

void StationController::frameContent(bool run_finished) {
  if (views_.map == nullptr || content_framed_final_) return;
  const std::optional<core::Stamp> last = history_->lastStamp();
  if (!last || last == content_framed_until_) return;
  // While the pipeline runs, at most twice a second: the whole track is read each time.
  const auto now = std::chrono::steady_clock::now();
  if (!run_finished && content_framed_until_ && now - content_framed_at_ < std::chrono::milliseconds(500)) return;
  std::optional<MapView::Extent> extent;
  const auto include = [&extent](const Eigen::Vector2d& p) {
    if (!extent) extent = MapView::Extent{p, p};
    extent->min_m = extent->min_m.cwiseMin(p);
    extent->max_m = extent->max_m.cwiseMax(p);
  };
  for (const core::StateHistory::TrackPoint& p : history_->track(*last)) {
    include(p.estimate.translation());
    if (p.truth) include(p.truth->translation());
  }
  if (const core::StationStatePtr newest = history_->newest(); newest && newest->snapshot) {
    for (const core::LandmarkEstimate& l : newest->snapshot->landmarks) include(l.position_m);
  }
  if (!extent) return;
  content_framed_until_ = last;
  content_framed_at_ = now;
  content_framed_final_ = run_finished;
  views_.map->setContentExtent(extent);
  views_.map->fitView();
}

void StationController::draw(const core::StationStatePtr& state) {
  shown_ = state;
  recalled_new_ = false;
  drawn_history_revision_ = history_->revision();
  drawPictures(*state);
  if (views_.map != nullptr && state->snapshot) {
    const core::Snapshot& snapshot = *state->snapshot;
    const core::SnapshotPtr cloud = state->cloud_thinned ? history_->cloudAt(state->stamp) : nullptr;
    if (cloud) {
      // The history kept the particle cloud of a nearby state only: draw that one.
      core::Snapshot with_cloud = snapshot;
      with_cloud.particles = cloud->particles;
      views_.map->setEstimate(with_cloud);
    } else {
      views_.map->setEstimate(snapshot);
    }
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
  emit stateDrawn(state);
}

void StationController::drawPictures(const core::StationState& state) {
  // The state's own pictures, or the ones read back from the log at its stamps; a picture is
  // drawn only together with the overlay of the same state.
  std::shared_ptr<const core::ForwardFrame> forward = state.forward;
  std::shared_ptr<const core::DownwardFrame> downward = state.downward;
  const core::PictureRequest wanted{forward ? std::nullopt : state.forward_stamp,
                                    downward ? std::nullopt : state.downward_stamp};
  if (recalled_ && recalled_->request == wanted) {
    if (!forward) forward = recalled_->forward;
    if (!downward) downward = recalled_->downward;
  } else if (recall_ && (wanted.forward || wanted.downward)) {
    if (!(wanted == recall_wanted_)) {
      recall_wanted_ = wanted;
      recall_->request(wanted);
    }
  }
  const bool recalling = recall_ != nullptr && recall_wanted_ == wanted && !(recalled_ && recalled_->request == wanted);
  const QString not_kept = tr("picture not kept at this time (older than the history's picture window)");
  if (views_.forward != nullptr) {
    if (forward) {
      if (forward != drawn_forward_) views_.forward->setFrame(toQImage(forward->image_bgr), forward->header.capture);
      views_.forward->setOverlay(state.laser ? laserOverlay(*state.laser, forward_camera_) : std::vector<OverlayMark>{},
                                 state.laser_stamp);
      drawn_forward_ = forward;
    } else if (!(recalling && wanted.forward)) {  // while reading back, the last pair stays
      views_.forward->clearFrame(state.forward_stamp ? not_kept : QString());
      views_.forward->setOverlay({}, std::nullopt);
      drawn_forward_.reset();
    }
  }
  if (views_.downward != nullptr) {
    if (downward) {
      if (downward != drawn_downward_) views_.downward->setFrame(toQImage(downward->image), downward->header.capture);
      drawn_downward_ = downward;
    } else if (!(recalling && wanted.downward)) {
      views_.downward->clearFrame(state.downward_stamp ? not_kept : QString());
      drawn_downward_.reset();
    }
  }
}

}  // namespace tankside::gui
