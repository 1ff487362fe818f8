#pragma once
// The station's spine on the GUI side (architecture.md, "The station's spine"): owns the
// event source, the pipeline worker and the state history; drives the timeline; and on one
// ~30 Hz tick hands the state at the timeline's cursor to every view. The views draw what
// they are given and keep no history of their own.
//
// Replay: playing, the cursor follows the newest state; paused, the cursor stays; dragging
// the timeline shows the states kept in the history, and releasing it seeks (the worker
// re-runs from the nearest checkpoint, so the pictures come back too). Live: the cursor
// follows the newest state unless dragged back; "Live" returns to it.

#include <map>
#include <memory>
#include <optional>
#include <utility>

#include <QObject>
#include <QString>
#include <QTimer>

#include "tankside/core/logging/logger.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/event_source.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/pipeline/state_history.h"
#include "tankside/core/pipeline/station_state.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/sim_options.h"

namespace tankside::gui {

class CameraView;
class MapView;
class ResponsivenessProbe;
class Timeline;

struct StationViews {
  CameraView* forward = nullptr;
  CameraView* downward = nullptr;
  MapView* map = nullptr;
  Timeline* timeline = nullptr;
};

class StationController : public QObject {
  Q_OBJECT

 public:
  StationController(core::ParameterRegistry& registry, core::Logger& logger, StationViews views,
                    QObject* parent = nullptr);
  ~StationController() override;

  // Each replaces what runs now and returns an empty string, or the reason it could not
  // (then what ran before keeps running).
  QString openSimulation(const core::Scenario& scenario, const core::SimOptions& options, double speed = 1.0);
  QString openLog(const QString& path);
  // A live vehicle (tankside-cli vehicle ...) at `endpoint` (host:port): the link connects
  // in the background and reconnects by itself, so a vehicle started later is picked up.
  QString openVehicle(const QString& endpoint);
  void closeSource();

  void togglePlay();
  void setPaused(bool paused);
  void stepFrame();
  void setRate(double rate);
  void seek(core::Stamp t);   // replay: re-run to t; live: show the history at t
  void scrub(core::Stamp t);  // show the history at t, nothing re-run
  void followNewest();
  void setLoop(std::optional<std::pair<core::Stamp, core::Stamp>> loop);

  bool hasSource() const { return source_ != nullptr; }
  bool isLive() const { return description_.live; }
  bool isPaused() const { return paused_; }
  const core::SourceDescription& description() const { return description_; }
  core::StationStatePtr shownState() const { return shown_; }
  core::Stamp cursor() const { return cursor_; }
  const core::StateHistory& history() const { return *history_; }
  const core::PipelineWorker* worker() const { return worker_.get(); }
  const core::CameraModel& forwardCamera() const { return forward_camera_; }
  ResponsivenessProbe* probe() const { return probe_; }
  QString sourceSummary() const;

  // Draws now what the next tick would (tests, screenshots).
  void tickNow() { tick(); }
  // Stops the pipeline where it is and returns it (null without a source): what a replay
  // computed, to compare or export. Opening a source again starts a new one.
  const core::SensorPipeline* stopPipeline();

 signals:
  void sourceChanged(const QString& title);
  void problem(const QString& text);  // a message for the window (bad log, refused setting)
  void summaryChanged(const QString& text);
  // The pipeline's refusals changed: per parameter and per module (StationState's).
  void refusalsChanged(const std::map<std::string, std::string>& by_parameter,
                       const std::map<std::string, std::string>& by_module);

 private:
  void start(std::unique_ptr<core::EventSource> source, const core::Pose2& start);
  void stop();
  void tick();
  void draw(const core::StationStatePtr& state);

  core::ParameterRegistry& registry_;
  core::Logger& logger_;
  StationViews views_;
  ResponsivenessProbe* probe_ = nullptr;
  QTimer tick_timer_;

  std::unique_ptr<core::EventSource> source_;
  std::unique_ptr<core::StateHistory> history_;
  std::unique_ptr<core::PipelineWorker> worker_;
  core::SourceDescription description_;
  core::CameraModel forward_camera_;

  bool paused_ = false;
  bool following_ = true;  // the cursor is the newest state's time
  core::Stamp cursor_;
  core::StationStatePtr shown_;
  std::uint64_t drawn_history_revision_ = 0;
  core::Stamp drawn_track_until_;
  std::shared_ptr<const core::ForwardFrame> drawn_forward_;
  std::shared_ptr<const core::DownwardFrame> drawn_downward_;
  std::size_t problems_reported_ = 0;
  std::map<std::string, std::string> refusals_reported_;
  std::optional<std::map<std::string, std::string>> refusals_emitted_;
  bool error_reported_ = false;
};

}  // namespace tankside::gui
