#pragma once
// The station's spine on the GUI side (architecture.md, "The station's spine"): owns the
// event source, the pipeline worker and the state history; drives the timeline; and on one
// ~30 Hz tick hands the state at the timeline's cursor to every view. The views draw what
// they are given and keep no history of their own.
//
// Replay (a recorded log): opening starts the pre-run, the pipeline run over the whole log
// at once (unpaced, in the background, with its progress on the timeline, cancellable), which
// fills the history with every published state. Playing moves the cursor through the history
// at the chosen rate (waiting at the end of what was run while the pre-run is behind); a
// seek or a drag anywhere in what was run is a lookup in the history, nothing is re-run; the
// pictures older than the history's picture window are read back from the log at the state's
// stamps (PictureRecall, on its own thread) and drawn with that state's overlay. A seek past
// what was run carries the run on to there. Live: the cursor follows the newest state unless
// dragged back; "Live" returns to it.

#include <chrono>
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
#include "tankside/core/pipeline/picture_recall.h"
#include "tankside/core/pipeline/pipeline_worker.h"
#include "tankside/core/pipeline/state_history.h"
#include "tankside/core/pipeline/station_state.h"
#include "tankside/core/sim/scenario.h"
#include "tankside/core/sim/sim_options.h"
#include "tankside/net/vehicle_link.h"

namespace tankside::net {
class VehicleLinkSource;
}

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
  // The pipeline starts once the vehicle has described itself (its forward camera's
  // calibration, where it starts, the tank's outline), so the views draw the vehicle's own.
  QString openVehicle(const QString& endpoint);
  // The live vehicle's link while one is open (waiting for it or watching it), else null.
  net::VehicleLink* vehicleLink() const { return link_.get(); }
  bool waitingForVehicle() const { return pending_link_ != nullptr; }
  // Every message a vehicle link accepts goes to `tap` too (the station's recorder); for the
  // links opened after the call.
  void setLinkTap(net::VehicleLink::RawTap tap) { link_tap_ = std::move(tap); }
  void closeSource();

  void togglePlay();
  void setPaused(bool paused);
  void stepFrame();
  void setRate(double rate);
  void seek(core::Stamp t);   // replay: re-run to t; live: show the history at t
  void scrub(core::Stamp t);  // show the history at t, nothing re-run
  void followNewest();
  void setLoop(std::optional<std::pair<core::Stamp, core::Stamp>> loop);
  // Replay: the run over the whole log (opening starts it); cancelled, the history keeps what
  // was run; re-run starts afresh from the log's start with the parameters now in force.
  void runToEnd();
  void cancelRun();
  void rerun();

  bool hasSource() const { return source_ != nullptr; }
  bool isLive() const { return description_.live; }
  bool isPaused() const { return paused_; }
  const core::SourceDescription& description() const { return description_; }
  core::StationStatePtr shownState() const { return shown_; }
  core::Stamp cursor() const { return cursor_; }
  const core::StateHistory& history() const { return *history_; }
  const core::PipelineWorker* worker() const { return worker_.get(); }
  // The pictures drawn with the shown state (its own, or read back from the log); null when
  // not drawn (yet).
  std::shared_ptr<const core::ForwardFrame> drawnForward() const { return drawn_forward_; }
  std::shared_ptr<const core::DownwardFrame> drawnDownward() const { return drawn_downward_; }
  // Replay: the run's progress shows on the timeline (a pre-run or a seek past what was run).
  bool runShown() const { return run_shown_; }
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
  // A re-run of the open log is about to start: the history still holds the run before it.
  void rerunStarted();
  void vehicleLinkChanged();  // a link opened or closed (vehicleLink())
  // After the views above drew `state` (the state at the cursor), for the views added beside
  // them (review_controller.h).
  void stateDrawn(const core::StationStatePtr& state);
  // The pipeline's refusals changed: per parameter and per module (StationState's).
  void refusalsChanged(const std::map<std::string, std::string>& by_parameter,
                       const std::map<std::string, std::string>& by_module);

 private:
  void start(std::unique_ptr<core::EventSource> source, const core::Pose2& start);
  void stop();
  void tick();
  void tickReplay(const core::SourceStatus& status);
  void draw(const core::StationStatePtr& state);
  void drawPictures(const core::StationState& state);
  void anchorPlayback();
  // Without the tank's outline, a replay's map frames the extent of its tracks and landmarks
  // (as far as the pipeline ran), never the whole grid.
  void frameContent(bool run_finished);
  void startPendingLink();
  void dropLink();

  core::ParameterRegistry& registry_;
  core::Logger& logger_;
  StationViews views_;
  ResponsivenessProbe* probe_ = nullptr;
  QTimer tick_timer_;

  // The live vehicle's link, declared before source_ so that it outlives the source that
  // reads it; the source waits in pending_link_ until the vehicle has described itself.
  std::unique_ptr<net::VehicleLink> link_;
  std::unique_ptr<net::VehicleLinkSource> pending_link_;
  std::int64_t described_at_ns_ = 0;
  std::uint64_t link_restarts_drawn_ = 0;
  net::VehicleLink::RawTap link_tap_;
  std::unique_ptr<core::EventSource> source_;
  std::unique_ptr<core::StateHistory> history_;
  std::unique_ptr<core::PipelineWorker> worker_;
  std::unique_ptr<core::PictureRecall> recall_;  // mission logs only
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

  // Replay's playback through the history: the cursor is anchor_stamp_ + rate_ x the wall
  // time since anchor_wall_.
  double rate_ = 1.0;
  std::chrono::steady_clock::time_point anchor_wall_{};
  core::Stamp anchor_stamp_;
  std::optional<std::pair<core::Stamp, core::Stamp>> loop_;
  bool run_shown_ = false;
  bool waiting_for_run_ = false;  // playing, at the end of what was run
  bool step_waiting_ = false;     // a step past what was run: the worker steps
  core::PictureRequest recall_wanted_;
  std::optional<core::RecalledPictures> recalled_;
  bool recalled_new_ = false;
  std::optional<core::Stamp> content_framed_until_;  // frameContent()'s last look
  std::chrono::steady_clock::time_point content_framed_at_{};
  bool content_framed_final_ = false;
};

}  // namespace tankside::gui
