#pragma once
// The frozen forward frame: one picture held still while the `laser.*` parameters are tuned.
// Every `laser.*` change re-runs the rangefinder on that picture at once (core::LaserPreview,
// on the GUI thread, coalesced when a preset changes many values) and redraws the layers of
// the seed paper's method over it: the sampled columns, the maxima found in each (coloured by
// their group: cyan upper line, magenta lower, grey in none), the fitted line rows per segment
// (green for a reading, amber for a refused segment), and per segment its depth or the
// reason it has none. The caption says how long the last edit took to reach the screen.
//
// The live forward view goes on showing the run; this view is its still copy.

#include <chrono>
#include <functional>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <QImage>
#include <QRectF>
#include <QWidget>

#include "tankside/core/camera/camera_model.h"
#include "tankside/core/laser/laser_preview.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/core/params/parameter_registry.h"

class QCheckBox;
class QLabel;

namespace tankside::gui {

class GuiThreadRelay;

class FrozenLaserCanvas : public QWidget {
  Q_OBJECT

 public:
  explicit FrozenLaserCanvas(QWidget* parent = nullptr);
  void setContent(const QImage& image, const core::LaserPreviewResult* result, QString caption);
  struct Layers {
    bool columns = true;
    bool maxima = true;
    bool lines = true;
    bool labels = true;
  };
  void setLayers(Layers layers);
  std::uint64_t paints() const { return paints_; }
  // Where each segment's depth (or reason) label is drawn, one entry per segment of the
  // result: no two overlap and none leaves the picture; nullopt where there was no room, for
  // a label that the segment's tooltip still gives (as it gives every segment's).
  std::vector<std::optional<QRectF>> depthLabelRects() const;
  // The tooltip at `at` (canvas pixels): the segment under it and its depth or reason.
  QString segmentTextAt(const QPoint& at) const;

 signals:
  void painted();

 protected:
  void paintEvent(QPaintEvent* event) override;
  bool event(QEvent* event) override;

 private:
  QRect pictureRect() const;
  QFont labelFont() const;
  QImage image_;
  const core::LaserPreviewResult* result_ = nullptr;
  QString caption_;
  Layers layers_;
  std::uint64_t paints_ = 0;
};

class FrozenLaserView : public QWidget {
  Q_OBJECT

 public:
  explicit FrozenLaserView(core::ParameterRegistry& registry, QWidget* parent = nullptr);
  ~FrozenLaserView() override;

  // Where the Freeze button takes its picture from: the forward frame shown now and its
  // camera, or nullopt when there is none.
  using FrameSource = std::function<std::optional<std::pair<core::ForwardFrame, core::CameraModel>>()>;
  void setFrameSource(FrameSource source) { frame_source_ = std::move(source); }

  // Holds `frame` (of `camera`) and runs the rangefinder on it with the registry's `laser.*`.
  void freeze(const core::ForwardFrame& frame, const core::CameraModel& camera);
  void release();
  bool isFrozen() const { return preview_ != nullptr; }
  // The caption's stamp counts from `origin` (time_text.h).
  void setTimeOrigin(core::Stamp origin);
  core::Stamp frozenStamp() const { return stamp_; }

  // The last run on the frozen frame (empty scan before the first).
  const core::LaserPreviewResult& result() const { return result_; }
  std::uint64_t runs() const { return runs_; }
  FrozenLaserCanvas* canvas() const { return canvas_; }
  // From the last `laser.*` change to the end of the paint that showed its overlay (ms).
  std::optional<double> lastEditToOverlayMs() const { return last_edit_to_overlay_ms_; }

 signals:
  // The rangefinder ran again on the frozen frame (the canvas repaints next).
  void rerun();

 private:
  void runNow();
  void refreshCanvas();

  core::ParameterRegistry& registry_;
  FrameSource frame_source_;
  FrozenLaserCanvas* canvas_ = nullptr;
  QLabel* status_ = nullptr;
  QCheckBox* columns_ = nullptr;
  QCheckBox* maxima_ = nullptr;
  QCheckBox* lines_ = nullptr;
  QCheckBox* labels_ = nullptr;
  std::unique_ptr<core::LaserPreview> preview_;
  core::LaserPreviewResult result_;
  QImage image_;
  core::Stamp stamp_;
  core::Stamp time_origin_;
  std::uint64_t runs_ = 0;
  double last_run_ms_ = 0.0;
  bool run_posted_ = false;
  std::optional<std::chrono::steady_clock::time_point> edit_time_;
  std::optional<double> last_edit_to_overlay_ms_;
  std::shared_ptr<GuiThreadRelay> relay_;
  int listener_ = 0;
};

}  // namespace tankside::gui
