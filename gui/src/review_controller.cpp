#include "review_controller.h"

#include <algorithm>
#include <limits>

#include <QTimer>

#include "camera_view.h"
#include "map_view.h"
#include "plot_panel.h"
#include "tankside/core/params/parameter_spec.h"
#include "tankside/core/review/plot_csv.h"
#include "tankside/core/review/trajectory_csv.h"
#include "tankside/core/version.h"
#include "vo_overlay.h"

namespace tankside::gui {

namespace {

QColor qColour(const std::string& hex) { return QColor(QString::fromStdString(hex)); }

}  // namespace

ReviewController::ReviewController(const core::ParameterRegistry& registry, MapView* map, PlotPanel* plots,
                                   CameraView* downward, QObject* parent)
    : QObject(parent), registry_(registry), map_(map), plots_(plots), downward_(downward) {
  plot_timer_ = new QTimer(this);
  plot_timer_->setSingleShot(true);
  plot_timer_->setInterval(300);
  connect(plot_timer_, &QTimer::timeout, this, &ReviewController::refreshPlots);
}

std::string ReviewController::setSource(const std::string& name, const std::string& log_path) {
  name_ = name;
  log_path_ = log_path;
  bookmarks_.clear();
  if (log_path_.empty()) return {};
  const core::BookmarkReadResult read = core::readBookmarks(core::bookmarkSidecarPath(log_path_));
  bookmarks_ = read.bookmarks;
  return read.error;
}

std::string ReviewController::bookmarkPath() const {
  return log_path_.empty() ? std::string() : core::bookmarkSidecarPath(log_path_);
}

void ReviewController::showState(const core::SnapshotPtr& snapshot, const core::LaserScan* new_laser,
                                 const core::VoFrameResult* new_vo) {
  if (!snapshot) return;
  last_ = snapshot;
  recorder_.record(*snapshot, new_laser, new_vo);
  map_->setCurrentStep(*snapshot);
  drawReferenceTracks();
  if (new_vo != nullptr) {
    VoOverlay overlay = voOverlayFrom(*new_vo);
    downward_->setOverlayRects(std::move(overlay.rects), overlay.caption);
  }
  if (!plot_timer_->isActive()) plot_timer_->start();
}

void ReviewController::drawReferenceTracks() {
  std::vector<MapTrackLayer> layers;
  if (const core::FilterTrack* dr = recorder_.deadReckoningTrack()) {
    MapTrackLayer layer{"deadreckon", qColour(core::trackColour("deadreckon")), {}};
    for (const core::TrajectoryRow& row : dr->rows) layer.points_m.push_back(row.world_from_body.translation());
    layers.push_back(std::move(layer));
  }
  map_->setReferenceTracks(layers);
}

void ReviewController::setCursorTime(double t_s) {
  cursor_t_s_ = t_s;
  plots_->setCursorTime(t_s);
}

void ReviewController::reset() {
  recorder_.clear();
  last_.reset();
  map_->clearCurrentStep();
  map_->setReferenceTracks({});
  downward_->setOverlayRects({});
  refreshPlots();
}

void ReviewController::refreshPlots() {
  plot_timer_->stop();
  plots_->setPlots(core::reviewPlots(recorder_.data()));
  plots_->setCursorTime(cursor_t_s_);
}

void ReviewController::addBookmark(const core::Bookmark& bookmark) {
  core::insertBookmark(bookmarks_, bookmark);
  if (!log_path_.empty()) core::writeBookmarks(bookmarkPath(), bookmarks_);
}

void ReviewController::exportTrajectoryCsv(const std::string& path) const {
  const core::FilterTrack* track = recorder_.estimateTrack();
  core::writeTrajectoryCsvFile(path, track != nullptr ? track->rows : std::vector<core::TrajectoryRow>{});
}

void ReviewController::exportMapCsv(const std::string& path) const {
  core::writeMapCsvFile(path, last_ ? last_->landmarks : std::vector<core::LandmarkEstimate>{});
}

void ReviewController::exportPlotCsv(const std::string& path) const {
  // Each plot is already clipped to what its view shows.
  core::writePlotCsvFile(path, plots_->visiblePlots(), -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::infinity());
}

core::MissionReport ReviewController::report() const {
  const core::ReviewData& data = recorder_.data();
  core::MissionReport report;
  report.title = "Mission report: " + (name_.empty() ? std::string("station") : name_);
  report.source = log_path_.empty() ? name_ : log_path_;
  report.generator = std::string("tankside ") + core::kVersion;
  report.notes.push_back(
      "Drawn from the states the station showed: one row per published state, which may be fewer than "
      "the filter's steps; `tankside-cli report` on the log gives every step.");
  if (data.truth.empty()) report.notes.push_back("the source has no truth: no error plots and no accuracy metrics");
  for (const core::FilterTrack& track : data.tracks) {
    core::ReportFilterRow row;
    row.filter = track.filter;
    row.steps = track.rows.size();
    row.landmarks = track.filter != "deadreckon" && last_ ? last_->landmarks.size() : 0;
    row.metrics = core::evaluateTrajectory(track.rows, data.truth);
    report.filters.push_back(std::move(row));
  }
  report.map = core::mapDrawingFrom(data, last_ ? last_->landmarks : std::vector<core::LandmarkEstimate>{}, {},
                                    outline_m_);
  report.plots = core::reviewPlots(data);
  for (const auto& [name, value] : registry_.values()) {
    report.parameters.emplace_back(name, core::formatParameterValue(value));
  }
  if (!data.truth.empty() || !data.tracks.empty()) {
    double t0 = std::numeric_limits<double>::infinity();
    double t1 = -t0;
    for (const core::FilterTrack& track : data.tracks) {
      if (track.rows.empty()) continue;
      t0 = std::min(t0, track.rows.front().t_s);
      t1 = std::max(t1, track.rows.back().t_s);
    }
    if (t1 >= t0) report.statistics.emplace_back("time reviewed (s)", std::to_string(t1 - t0));
  }
  report.statistics.emplace_back("states shown", std::to_string(last_ ? last_->step : 0));
  report.statistics.emplace_back("forward frames with ranges", std::to_string(data.laser.size()));
  report.statistics.emplace_back("downward frames matched", std::to_string(data.vo.size()));
  if (last_) report.statistics.emplace_back("frames dropped", std::to_string(last_->diagnostics.dropped_frames));
  report.bookmarks = bookmarks_;
  return report;
}

void ReviewController::exportReport(const std::string& path) const { core::writeMissionReport(path, report()); }

}  // namespace tankside::gui
