#include "review_controller.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <QAction>
#include <QCoreApplication>
#include <QFileDialog>
#include <QInputDialog>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QTimer>

#include "camera_view.h"
#include "map_view.h"
#include "plot_panel.h"
#include "plot_view.h"
#include "station_controller.h"
#include "timeline.h"
#include "tankside/core/params/parameter_spec.h"
#include "tankside/core/review/log_bookmarks.h"
#include "tankside/core/review/plot_csv.h"
#include "tankside/core/review/trajectory_csv.h"
#include "tankside/core/version.h"
#include "vo_overlay.h"

namespace tankside::gui {

namespace {

constexpr int kRefreshMs = 700;
// The points of another run's track drawn on the map.
constexpr std::size_t kMaxOverlayPoints = 1500;

QColor qColour(const std::string& hex) { return QColor(QString::fromStdString(hex)); }

// Every sample `by_s` later (the plots count from the start of what is shown; the data keep
// the log's clock).
std::vector<core::Plot> shifted(std::vector<core::Plot> plots, double by_s) {
  for (core::Plot& plot : plots) {
    for (core::TimeSeries& s : plot.series) {
      for (double& t : s.t_s) t += by_s;
    }
  }
  return plots;
}

}  // namespace

ReviewController::ReviewController(const core::ParameterRegistry& registry, StationController& station,
                                   ReviewViews views, QObject* parent)
    : QObject(parent), registry_(registry), station_(station), views_(views) {
  refresh_timer_ = new QTimer(this);
  refresh_timer_->setInterval(kRefreshMs);
  connect(refresh_timer_, &QTimer::timeout, this, [this] { rebuild(false); });
  refresh_timer_->start();
  connect(&station_, &StationController::sourceChanged, this, &ReviewController::onSourceChanged);
  connect(&station_, &StationController::stateDrawn, this, &ReviewController::showState);
  if (views_.plots != nullptr) views_.plots->setPlots(core::reviewPlots(core::ReviewData{}));
}

void ReviewController::onSourceChanged() {
  const core::SourceDescription& d = station_.description();
  const bool log = d.kind == "mission_log" || d.kind == "text_log";
  recorder_.clear();
  earlier_tracks_.clear();
  plot_origin_s_.reset();
  recorded_any_ = false;
  recorded_revision_ = 0;
  recorded_restarts_ = 0;
  shown_.reset();
  if (views_.map != nullptr) {
    views_.map->clearCurrentStep();
    views_.map->setReferenceTracks({});
  }
  if (views_.downward != nullptr) views_.downward->setOverlayRects({});
  const std::string why = setSource(d.name, log ? d.name : std::string());
  if (!why.empty()) emit problem(QString::fromStdString(why));
  refreshPlots();
}

std::string ReviewController::setSource(const std::string& name, const std::string& log_path) {
  name_ = name;
  log_path_ = log_path;
  bookmarks_.clear();
  log_bookmarks_.clear();
  std::string problems;
  if (!log_path_.empty()) {
    const core::LogBookmarksResult recorded = core::readLogBookmarks(log_path_);
    log_bookmarks_ = recorded.bookmarks;
    for (const std::string& p : recorded.problems) problems += (problems.empty() ? "" : "; ") + p;
    const core::BookmarkReadResult read = core::readBookmarks(core::bookmarkSidecarPath(log_path_));
    bookmarks_ = read.bookmarks;
    if (!read.error.empty()) problems += (problems.empty() ? "" : "; ") + read.error;
  }
  showBookmarks();
  return problems;
}

void ReviewController::showBookmarks() {
  if (views_.timeline == nullptr) return;
  std::vector<TimelineBookmark> marks;
  for (const core::Bookmark& b : log_bookmarks_) {
    marks.push_back({core::Stamp::fromSeconds(b.t_s), QString::fromStdString(b.label)});
  }
  for (const core::Bookmark& b : bookmarks_) {
    marks.push_back({core::Stamp::fromSeconds(b.t_s), QString::fromStdString(b.label)});
  }
  std::stable_sort(marks.begin(), marks.end(),
                   [](const TimelineBookmark& a, const TimelineBookmark& b) { return a.time < b.time; });
  views_.timeline->setBookmarks(std::move(marks));
}

std::string ReviewController::bookmarkPath() const {
  return log_path_.empty() ? std::string() : core::bookmarkSidecarPath(log_path_);
}

void ReviewController::showState(const core::StationStatePtr& state) {
  if (!state || !state->snapshot) return;
  shown_ = state;
  const core::Snapshot& snapshot = *state->snapshot;
  if (views_.map != nullptr) {
    views_.map->setCurrentStep(snapshot);
    drawReferenceTracks(snapshot.stamp.seconds());
  }
  if (views_.downward != nullptr) {
    // The match drawn only over the very picture it was computed from: the state's own, or
    // the one the station reads back from the log at the same stamp (picture_recall.h).
    if (state->vo && state->downward_stamp && state->vo->header.capture == *state->downward_stamp) {
      VoOverlay overlay = voOverlayFrom(*state->vo);
      views_.downward->setOverlayRects(std::move(overlay.rects), overlay.caption);
    } else {
      views_.downward->setOverlayRects({});
    }
  }
  if (views_.plots != nullptr) views_.plots->setCursorTime(state->stamp.seconds() - plotOrigin());
}

void ReviewController::drawReferenceTracks(double until_s) {
  if (views_.map == nullptr) return;
  std::vector<MapTrackLayer> layers;
  MapTrackLayer layer{"deadreckon", qColour(core::trackColour("deadreckon")), {}};
  if (const core::FilterTrack* dr = recorder_.deadReckoningTrack()) {
    for (const core::TrajectoryRow& row : dr->rows) {
      if (row.t_s > until_s) break;
      layer.points_m.push_back(row.world_from_body.translation());
    }
  }
  // The history may have moved on since the plots were last rebuilt: the shown state's own
  // dead reckoning ends the track.
  if (shown_ && shown_->snapshot && shown_->snapshot->dead_reckoning) {
    layer.points_m.push_back(shown_->snapshot->dead_reckoning->translation());
  }
  if (!layer.points_m.empty()) layers.push_back(std::move(layer));
  // Other runs of the log are drawn whole: they are compared with the station's as a whole.
  for (const auto* tracks : {&earlier_tracks_, &comparison_tracks_}) {
    for (const core::FilterTrack& track : *tracks) {
      // Redrawn with every state: a long run is thinned to what a map can show.
      MapTrackLayer other{track.filter, qColour(core::trackColour(track.filter)), {}};
      const std::size_t step = std::max<std::size_t>(1, track.rows.size() / kMaxOverlayPoints);
      for (std::size_t i = 0; i < track.rows.size(); i += step) {
        other.points_m.push_back(track.rows[i].world_from_body.translation());
      }
      if (!track.rows.empty() && (track.rows.size() - 1) % step != 0) {
        other.points_m.push_back(track.rows.back().world_from_body.translation());
      }
      if (!other.points_m.empty()) layers.push_back(std::move(other));
    }
  }
  views_.map->setReferenceTracks(layers);
}

void ReviewController::refreshPlots() { rebuild(true); }

double ReviewController::plotOrigin() {
  if (!plot_origin_s_) {
    // A log's first stamp, else (a live link, the demo) the first state kept; fixed once known.
    const std::optional<core::Stamp> first = station_.description().first_stamp ? station_.description().first_stamp
                                                                                : station_.history().firstStamp();
    if (!first) return 0.0;
    plot_origin_s_ = first->seconds();
  }
  return *plot_origin_s_;
}

core::ReviewData ReviewController::plotData() const {
  core::ReviewData data = recorder_.data();
  for (const auto* tracks : {&earlier_tracks_, &comparison_tracks_}) {
    data.tracks.insert(data.tracks.end(), tracks->begin(), tracks->end());
  }
  return data;
}

void ReviewController::setComparisonTracks(std::vector<core::FilterTrack> tracks) {
  comparison_tracks_ = std::move(tracks);
  plots_stale_ = true;
  rebuild(false);
  drawReferenceTracks(shown_ ? shown_->stamp.seconds() : station_.cursor().seconds());
}

void ReviewController::keepEarlierRun() {
  refreshPlots();
  earlier_tracks_.clear();
  for (const core::FilterTrack& track : recorder_.data().tracks) {
    // The filter's track only: the dead reckoning shown is the new run's.
    if (track.filter == "deadreckon" || track.rows.empty()) continue;
    core::FilterTrack earlier = track;
    earlier.filter = "earlier:" + track.filter;
    earlier_tracks_.push_back(std::move(earlier));
  }
  plots_stale_ = true;
}

void ReviewController::dropEarlierRun() {
  earlier_tracks_.clear();
  plots_stale_ = true;
  rebuild(false);
  drawReferenceTracks(shown_ ? shown_->stamp.seconds() : station_.cursor().seconds());
}

void ReviewController::rebuild(bool even_hidden) {
  const core::StateHistory& history = station_.history();
  const std::uint64_t revision = history.revision();
  const bool drawable = views_.plots != nullptr && (even_hidden || views_.plots->isVisible());
  const bool recorded = recorded_any_ && revision == recorded_revision_;
  if (recorded && !(plots_stale_ && drawable)) {
    if (views_.plots != nullptr && !shown_) views_.plots->setCursorTime(station_.cursor().seconds() - plotOrigin());
    return;
  }
  if (!recorded) {
    recorded_any_ = true;
    recorded_revision_ = revision;
    // A replay sought back keeps the rest of its pass in the plots until the re-run is there
    // again; a new lap or source starts them afresh.
    const core::StationStatePtr newest = history.newest();
    const std::uint64_t restarts = newest ? newest->counters.restarts : recorded_restarts_;
    const bool same_pass = station_.description().seekable && !station_.isLive() && restarts == recorded_restarts_;
    recorded_restarts_ = restarts;
    const core::ReviewData earlier = same_pass ? recorder_.data() : core::ReviewData{};
    recorder_.recordHistory(history);
    if (same_pass) recorder_.extendWith(earlier);
    if (recorder_.data().truth.empty() && recorder_.statesRecorded() > 0) {
      truth_note_ = tr("This source has no ground truth: the position error, heading error and NEES plots "
                       "need it, so they are not drawn. The laser range and VO score plots are.");
    } else {
      truth_note_.clear();
    }
    plots_stale_ = true;
  }
  // A hidden Plots dock costs nothing but the recording (the map's dead-reckoning track).
  if (drawable) {
    views_.plots->setPlots(shifted(core::reviewPlots(plotData()), -plotOrigin()));
    views_.plots->setNote(truth_note_);
    views_.plots->setCursorTime((shown_ ? shown_->stamp.seconds() : station_.cursor().seconds()) - plotOrigin());
    plots_stale_ = false;
  }
}

void ReviewController::addBookmark(const core::Bookmark& bookmark) {
  core::insertBookmark(bookmarks_, bookmark);
  showBookmarks();
  if (!log_path_.empty()) core::writeBookmarks(bookmarkPath(), bookmarks_);
}

void ReviewController::exportTrajectoryCsv(const std::string& path) {
  refreshPlots();
  const core::FilterTrack* track = recorder_.estimateTrack();
  core::writeTrajectoryCsvFile(path, track != nullptr ? track->rows : std::vector<core::TrajectoryRow>{});
}

void ReviewController::exportMapCsv(const std::string& path) const {
  core::writeMapCsvFile(path, shown_ && shown_->snapshot ? shown_->snapshot->landmarks
                                                         : std::vector<core::LandmarkEstimate>{});
}

void ReviewController::exportPlotCsv(const std::string& path) {
  refreshPlots();
  // Each plot is already clipped to what its view shows; the file keeps the log's clock.
  core::writePlotCsvFile(path,
                         views_.plots != nullptr ? shifted(views_.plots->visiblePlots(), plotOrigin())
                                                 : std::vector<core::Plot>{},
                         -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
}

core::MissionReport ReviewController::report() {
  refreshPlots();
  const core::ReviewData& data = recorder_.data();
  const core::StationStatePtr newest = station_.history().newest();
  const core::SnapshotPtr last = newest ? newest->snapshot : nullptr;
  core::MissionReport report;
  report.title = "Mission report: " + (name_.empty() ? std::string("station") : name_);
  report.source = log_path_.empty() ? name_ : log_path_;
  report.generator = std::string("tankside ") + core::kVersion;
  report.notes.push_back(
      "Drawn from the states the station kept: one row per published state, which may be fewer than "
      "the filter's steps; `tankside-cli report` on the log gives every step.");
  if (!truth_note_.isEmpty()) report.notes.push_back(truth_note_.toStdString());
  for (const core::FilterTrack& track : data.tracks) {
    core::ReportFilterRow row;
    row.filter = track.filter;
    row.steps = track.rows.size();
    row.landmarks = track.filter != "deadreckon" && last ? last->landmarks.size() : 0;
    row.metrics = core::evaluateTrajectory(track.rows, data.truth);
    report.filters.push_back(std::move(row));
  }
  report.map = core::mapDrawingFrom(data, last ? last->landmarks : std::vector<core::LandmarkEstimate>{}, {},
                                    station_.description().outline_m);
  report.plots = core::reviewPlots(data);
  for (const auto& [name, value] : registry_.values()) {
    report.parameters.emplace_back(name, core::formatParameterValue(value));
  }
  if (const core::FilterTrack* track = recorder_.estimateTrack(); track != nullptr && !track->rows.empty()) {
    report.statistics.emplace_back("time reviewed (s)", std::to_string(track->rows.back().t_s - track->rows.front().t_s));
  }
  report.statistics.emplace_back("states kept", std::to_string(recorder_.statesRecorded()));
  report.statistics.emplace_back("forward frames with ranges", std::to_string(data.laser.size()));
  report.statistics.emplace_back("downward frames matched", std::to_string(data.vo.size()));
  if (newest) {
    report.statistics.emplace_back("events processed", std::to_string(newest->counters.events));
    report.statistics.emplace_back("frames dropped", std::to_string(newest->counters.dropped_frames));
  }
  report.bookmarks = log_bookmarks_;
  for (const core::Bookmark& b : bookmarks_) core::insertBookmark(report.bookmarks, b);
  return report;
}

void ReviewController::exportReport(const std::string& path) { core::writeMissionReport(path, report()); }

QImage ReviewController::renderView(const QString& view, int width_px) {
  if (view == "map" && views_.map != nullptr) return views_.map->renderImage(width_px);
  if (view == "forward" && views_.forward != nullptr) return views_.forward->renderImage(width_px);
  if (view == "downward" && views_.downward != nullptr) return views_.downward->renderImage(width_px);
  if (views_.plots != nullptr && views_.plots->view(view.toStdString()) != nullptr) {
    refreshPlots();
    // A plot renders only on screen: its tab comes to the front first.
    views_.plots->showPlot(view.toStdString());
    QCoreApplication::processEvents();
    return views_.plots->view(view.toStdString())->renderImage(width_px);
  }
  return {};
}

void ReviewController::exportViewPng(const QString& view, int width_px, const QString& path) {
  const QImage image = renderView(view, width_px);
  if (image.isNull()) throw std::runtime_error("no view named '" + view.toStdString() + "'");
  if (!image.save(path, "PNG")) throw std::runtime_error("cannot write " + path.toStdString());
}

void ReviewController::runExport(QWidget* dialogs, const QString& what, const QString& filter,
                                 const std::function<void(const std::string&)>& write) {
  const QString path = QFileDialog::getSaveFileName(dialogs, tr("Export %1").arg(what), QString(), filter);
  if (path.isEmpty()) return;
  try {
    write(path.toStdString());
  } catch (const std::exception& e) {
    QMessageBox::warning(dialogs, tr("Export %1").arg(what), QString::fromStdString(e.what()));
  }
}

void ReviewController::addMenus(QMenu* file, QMenuBar* bar, QWidget* dialogs) {
  QMenu* exports = new QMenu(tr("&Export"), file);
  // Before the separator and Quit at the end of the File menu.
  QAction* before = file->actions().size() >= 2 ? file->actions().at(file->actions().size() - 2) : nullptr;
  file->insertMenu(before, exports);
  exports->addAction(tr("&Trajectory CSV..."), this, [this, dialogs] {
    runExport(dialogs, tr("trajectory"), tr("CSV (*.csv)"), [this](const std::string& p) { exportTrajectoryCsv(p); });
  });
  exports->addAction(tr("&Map CSV..."), this, [this, dialogs] {
    runExport(dialogs, tr("map"), tr("CSV (*.csv)"), [this](const std::string& p) { exportMapCsv(p); });
  });
  exports->addAction(tr("&Plot data CSV (visible range)..."), this, [this, dialogs] {
    runExport(dialogs, tr("plot data"), tr("CSV (*.csv)"), [this](const std::string& p) { exportPlotCsv(p); });
  });
  exports->addAction(tr("View as &PNG..."), this, [this, dialogs] {
    QStringList views = {"map", "forward", "downward"};
    for (const char* key : {"position_error", "heading_error", "nees", "laser_range", "vo_score"}) views << key;
    bool ok = false;
    const QString view = QInputDialog::getItem(dialogs, tr("Export view"), tr("View:"), views, 0, false, &ok);
    if (!ok) return;
    const int width = QInputDialog::getInt(dialogs, tr("Export view"), tr("Width in pixels:"), 1920, 64, 16384, 1, &ok);
    if (!ok) return;
    runExport(dialogs, tr("view"), tr("PNG image (*.png)"),
              [this, view, width](const std::string& p) { exportViewPng(view, width, QString::fromStdString(p)); });
  });
  QAction* report_action = exports->addAction(tr("Mission &report (HTML)..."), this, [this, dialogs] {
    runExport(dialogs, tr("report"), tr("HTML (*.html)"), [this](const std::string& p) { exportReport(p); });
  });
  report_action->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+R")));

  QMenu* review = bar->addMenu(tr("&Review"));
  review->addAction(tr("Add &bookmark at the cursor..."), this, [this, dialogs] {
    const double t_s = station_.cursor().seconds();
    bool ok = false;
    const QString label = QInputDialog::getText(dialogs, tr("Bookmark"), tr("Label at t = %1 s:").arg(t_s, 0, 'f', 2),
                                                QLineEdit::Normal, QString(), &ok);
    if (!ok) return;
    const QString note =
        QInputDialog::getMultiLineText(dialogs, tr("Bookmark"), tr("Note (optional):"), QString(), &ok);
    try {
      addBookmark({t_s, label.toStdString(), ok ? note.toStdString() : std::string()});
    } catch (const std::exception& e) {
      emit problem(tr("bookmark kept until the station closes, but not saved: %1").arg(e.what()));
    }
  });
}

}  // namespace tankside::gui
