#pragma once
// The review side of the station: records the published states into a ReviewRecorder, draws
// the review layers (dead-reckoning and true tracks, the current scan with its lines, corners
// and association links, the VO template and match), keeps the plots on the time cursor,
// holds the bookmarks (saved beside the log, if there is one) and exports: trajectory and map
// CSV, the plots' visible data as CSV, and the mission report.

#include <memory>
#include <string>
#include <vector>

#include <QObject>

#include "tankside/core/laser/laser_scan.h"
#include "tankside/core/model/snapshot.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/review/bookmark_file.h"
#include "tankside/core/review/mission_report.h"
#include "tankside/core/review/review_recorder.h"
#include "tankside/core/vo/visual_odometry_stage.h"

class QTimer;

namespace tankside::gui {

class CameraView;
class MapView;
class PlotPanel;

class ReviewController : public QObject {
  Q_OBJECT

 public:
  ReviewController(const core::ParameterRegistry& registry, MapView* map, PlotPanel* plots, CameraView* downward,
                   QObject* parent = nullptr);

  // What is being reviewed: a name for titles and, for a log, its path (bookmarks are read
  // from beside it, and saved there). An empty path: a live source, bookmarks kept in memory.
  // Returns the problem reading the bookmarks, if any.
  std::string setSource(const std::string& name, const std::string& log_path = {});
  void setOutline(std::vector<std::vector<Eigen::Vector2d>> outline_m) { outline_m_ = std::move(outline_m); }

  // A state published by the pipeline, with the rangefinder and VO results that are new with
  // it (null when unchanged). Plots are redrawn at most every 300 ms.
  void showState(const core::SnapshotPtr& snapshot, const core::LaserScan* new_laser,
                 const core::VoFrameResult* new_vo);
  // Every plot's cursor.
  void setCursorTime(double t_s);
  // A new lap or log: everything recorded is dropped.
  void reset();
  // Draws the plots now from what was recorded.
  void refreshPlots();

  // Adds a bookmark and, with a log, rewrites the sidecar (throws std::runtime_error naming
  // it when it cannot be written; the bookmark is kept in memory all the same).
  void addBookmark(const core::Bookmark& bookmark);
  const std::vector<core::Bookmark>& bookmarks() const { return bookmarks_; }
  std::string bookmarkPath() const;

  // Exports; each throws std::runtime_error naming the path when it cannot be written.
  void exportTrajectoryCsv(const std::string& path) const;
  void exportMapCsv(const std::string& path) const;
  void exportPlotCsv(const std::string& path) const;  // every plot's visible time range
  void exportReport(const std::string& path) const;
  core::MissionReport report() const;

  const core::ReviewRecorder& recorder() const { return recorder_; }
  const core::SnapshotPtr& lastState() const { return last_; }

 private:
  void drawReferenceTracks();

  const core::ParameterRegistry& registry_;
  MapView* map_;
  PlotPanel* plots_;
  CameraView* downward_;
  QTimer* plot_timer_ = nullptr;
  core::ReviewRecorder recorder_;
  core::SnapshotPtr last_;
  std::string name_;
  std::string log_path_;
  std::vector<core::Bookmark> bookmarks_;
  std::vector<std::vector<Eigen::Vector2d>> outline_m_;
  double cursor_t_s_ = 0.0;
};

}  // namespace tankside::gui
