#pragma once
// The review side of the station, fed by the station controller (station_controller.h): the
// plots drawn from the whole run its StateHistory holds, with the timeline's cursor marked;
// and, for the state drawn at the cursor, the review layers: the dead-reckoning track up to
// that time beside the estimate's and the truth's, the current scan with its lines, corners
// and association links, the VO template and match on the downward picture. So every view
// follows the timeline's cursor, in replay and live.
//
// It also holds the bookmarks: those a mission log records itself (/station/bookmark) and
// those a reviewer adds, saved in a sidecar beside the log (bookmark_file.h; the log is never
// changed), all shown on the timeline when the log opens. And it exports: trajectory and map
// CSV, the plots' visible data as CSV, any view as PNG at a chosen width, the mission report.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QImage>
#include <QObject>
#include <QString>

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/station_state.h"
#include "tankside/core/review/bookmark_file.h"
#include "tankside/core/review/mission_report.h"
#include "tankside/core/review/review_recorder.h"

class QMenu;
class QMenuBar;
class QTimer;
class QWidget;

namespace tankside::gui {

class CameraView;
class MapView;
class PlotPanel;
class StationController;
class Timeline;

struct ReviewViews {
  MapView* map = nullptr;
  CameraView* forward = nullptr;
  CameraView* downward = nullptr;
  PlotPanel* plots = nullptr;
  Timeline* timeline = nullptr;
};

class ReviewController : public QObject {
  Q_OBJECT

 public:
  // Follows `station`: its source (sourceChanged), the state it draws (stateDrawn), its
  // history and cursor (a timer, about 1.5 Hz, rebuilds the plots when the history moved and
  // the Plots dock is on screen).
  ReviewController(const core::ParameterRegistry& registry, StationController& station, ReviewViews views,
                   QObject* parent = nullptr);

  // File > Export (trajectory, map, plot data, a view as PNG, the report) and a Review menu
  // (add a bookmark at the cursor); `dialogs` parents the file and text dialogs.
  void addMenus(QMenu* file, QMenuBar* bar, QWidget* dialogs);

  // What is reviewed: a name for titles and, for a log, its path (its bookmarks are read from
  // the log and from beside it; new ones are saved beside it). An empty path: a live source
  // or the demo, new bookmarks kept in memory. Returns what went wrong reading bookmarks,
  // empty when nothing did. The station's own source changes call it by themselves.
  std::string setSource(const std::string& name, const std::string& log_path = {});

  // The state drawn at the cursor: the map's review layers, the VO overlay, the plots' cursor.
  void showState(const core::StationStatePtr& state);
  // Rebuilds the plots from the station's history now (when it moved since the last time).
  void refreshPlots();

  // Adds a reviewer's bookmark and, with a log, rewrites the sidecar (throws
  // std::runtime_error naming it when it cannot be written; the bookmark is kept in memory
  // all the same).
  void addBookmark(const core::Bookmark& bookmark);
  const std::vector<core::Bookmark>& bookmarks() const { return bookmarks_; }          // the sidecar's
  const std::vector<core::Bookmark>& logBookmarks() const { return log_bookmarks_; }   // the log's own
  std::string bookmarkPath() const;

  // Exports; each throws std::runtime_error naming the path when it cannot be written.
  void exportTrajectoryCsv(const std::string& path);
  void exportMapCsv(const std::string& path) const;
  void exportPlotCsv(const std::string& path);  // every plot's visible time range
  void exportReport(const std::string& path);
  core::MissionReport report();
  // One view ("map", "forward", "downward", or a plot's key such as "position_error") as an
  // image `width_px` wide, rendered at that resolution; a null image for an unknown name.
  QImage renderView(const QString& view, int width_px);
  // Throws std::runtime_error naming the view or the path when it cannot be written.
  void exportViewPng(const QString& view, int width_px, const QString& path);

  // What the plots show: one row per state of the history (at one time, the last), and for a
  // replay sought back, the rest of the pass beyond where the re-run is.
  const core::ReviewRecorder& recorder() const { return recorder_; }
  const core::StationStatePtr& shownState() const { return shown_; }
  // Why the error plots are empty ("no ground truth ..."), or empty.
  QString truthNote() const { return truth_note_; }

  // Other runs of the same log drawn over the station's own, on the map (whole tracks) and
  // in the error and NEES plots: the A/B comparison's (comparison_panel.h), each labelled
  // "A:ekf", "B:fastslam"; replaced whole by each call.
  void setComparisonTracks(std::vector<core::FilterTrack> tracks);
  // The run before the last re-run, kept when a re-run starts (labelled "earlier:ekf"), so
  // the new trajectory and curves show over the old; a new source drops it.
  void keepEarlierRun();
  void dropEarlierRun();
  const std::vector<core::FilterTrack>& earlierTracks() const { return earlier_tracks_; }
  // The series the plots draw: the station's run, then the earlier run, then the compared ones.
  core::ReviewData plotData() const;
  // The plots' time axis counts from this log time (s): a log's first stamp, or the first
  // state of a live link or the demo (whose stamps may be wall-clock epoch seconds). The
  // plot CSV export keeps the log's clock.
  double plotOrigin();

 signals:
  void problem(const QString& text);  // for the window's message bar

 private:
  void onSourceChanged();
  // Records the history again when it moved; draws the plots when they are on screen (or
  // `even_hidden`).
  void rebuild(bool even_hidden);
  void drawReferenceTracks(double until_s);
  void showBookmarks();
  void runExport(QWidget* dialogs, const QString& what, const QString& filter,
                 const std::function<void(const std::string&)>& write);

  const core::ParameterRegistry& registry_;
  StationController& station_;
  ReviewViews views_;
  QTimer* refresh_timer_ = nullptr;
  core::ReviewRecorder recorder_;
  std::uint64_t recorded_revision_ = 0;
  std::uint64_t recorded_restarts_ = 0;
  bool plots_stale_ = false;
  bool recorded_any_ = false;
  core::StationStatePtr shown_;
  std::string name_;
  std::string log_path_;
  std::vector<core::Bookmark> bookmarks_;
  std::vector<core::Bookmark> log_bookmarks_;
  QString truth_note_;
  std::vector<core::FilterTrack> comparison_tracks_;
  std::vector<core::FilterTrack> earlier_tracks_;
  std::optional<double> plot_origin_s_;
};

}  // namespace tankside::gui
