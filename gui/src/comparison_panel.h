#pragma once
// The Compare dock: A/B on the open log. Two parameter sets (the parameters in force, a
// bundled preset or a preset file, each over the defaults as `compare --params` does), each
// with its filter (as the set says, or EKF, FastSLAM, dead reckoning: EKF against FastSLAM
// is one click), run side by side in the background (core::LogComparisonRun, a thread each)
// with their progress and a Cancel button. When both are done, a table of their metrics
// (ATE, RMSE, max and final error, mean NEES, filter runtime, steps, landmarks; A, B and
// B - A: the rows and figures `tankside-cli compare --init-from-truth` prints), the
// parameters in which the two sets differ, and, through resultsChanged(), their tracks on
// the map and their error and NEES curves on the plots (review_controller.h).
//
// Recorded logs only: with the demo or a live vehicle the dock says so and cannot run.

#include <array>
#include <map>
#include <string>
#include <memory>
#include <vector>

#include <QString>
#include <QStringList>
#include <QWidget>

#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/review/log_comparison.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QTimer;

namespace tankside::gui {

class ComparisonPanel : public QWidget {
  Q_OBJECT

 public:
  // The first entries of a set's parameter choice; the bundled presets follow, then the
  // preset files chosen so far.
  static constexpr const char* kInForce = "parameters in force";
  static constexpr const char* kChooseFile = "preset file...";
  // The filter choice: the set's own slam.filter, or one of the filters.
  static constexpr const char* kFilterAsSet = "filter as set";

  explicit ComparisonPanel(const core::ParameterRegistry& registry, QWidget* parent = nullptr);
  ~ComparisonPanel() override;

  // The log the runs read (a mission log or text log); empty when none is open. A new log
  // cancels the runs on and drops the results.
  void setLog(const QString& path);
  QString log() const { return log_; }

  // Set A (0) or B (1): `parameters` is kInForce, a bundled preset's name or a preset file's
  // path; `filter` is kFilterAsSet, "ekf", "fastslam" or "deadreckon".
  void choose(int set, const QString& parameters, const QString& filter);
  // Starts both runs, as the Run button does; false (with the reason in statusText()) when
  // they cannot start (no log, a preset refused).
  bool run();
  void cancel();
  bool running() const;
  // Clears the results (and their tracks and curves).
  void clear();

  // Once both runs are done: A then B. Empty before, or after a cancel or a failure.
  const std::vector<core::ComparisonResult>& results() const { return results_; }
  // The table as shown: one row per metric of core::comparisonMetrics(), columns A, B, B - A.
  QTableWidget* table() const { return table_; }
  QString statusText() const;
  QString differencesText() const;
  bool overlaysShown() const;

  // The tracks to draw over the station's own run: the results' when shown, else none.
  std::vector<core::FilterTrack> overlayTracks() const;

 signals:
  // The results changed (done, cleared) or their overlays were turned on or off; the
  // review draws overlayTracks().
  void resultsChanged();

 private:
  struct SetControls {
    QComboBox* parameters = nullptr;
    QComboBox* filter = nullptr;
    QProgressBar* progress = nullptr;
  };
  // The values of set `set`, or the reason they cannot be built (in `why`).
  std::map<std::string, core::ParameterValue> valuesOf(int set, QString& why) const;
  QString describeSet(int set) const;
  void poll();
  void finish();
  void fillTable();
  void setStatus(const QString& text);
  void chooseFile(int set);
  void updateEnabled();

  const core::ParameterRegistry& registry_;
  QString log_;
  std::array<SetControls, 2> sets_{};
  std::array<QString, 2> set_titles_;
  QPushButton* run_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* clear_ = nullptr;
  QCheckBox* show_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* differences_ = nullptr;
  QTableWidget* table_ = nullptr;
  QTimer* poll_ = nullptr;
  std::array<std::unique_ptr<core::LogComparisonRun>, 2> runs_;
  std::vector<core::ComparisonResult> results_;
};

}  // namespace tankside::gui
