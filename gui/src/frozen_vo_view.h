#pragma once
// The frozen pair of downward frames: two consecutive floor pictures held still while the
// `vo.*` parameters are tuned. Every `vo.*` change re-runs the visual odometry on the pair
// (core::VoPreview, on the GUI thread) and redraws what it looked at: the template taken
// from the previous frame, where it was matched in the current one (the shift found), and the
// correlation surface of eq. 12 with its highest peak, and says the shift, the score and, for
// a refused pair, why.
//
// Freeze takes the downward frame shown now as the previous one and the next one that
// arrives as the current one (while paused, step or play to bring it).

#include <functional>
#include <memory>
#include <optional>

#include <utility>

#include <QImage>
#include <QTimer>
#include <QWidget>

#include "tankside/core/model/sensor_event.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/vo/vo_preview.h"

class QLabel;

namespace tankside::gui {

class GuiThreadRelay;

class FrozenVoCanvas : public QWidget {
  Q_OBJECT

 public:
  explicit FrozenVoCanvas(QWidget* parent = nullptr);
  void setContent(const QImage& previous, const QImage& current, const core::VoPreviewResult* result);

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QImage previous_;
  QImage current_;
  QImage surface_;
  std::pair<double, double> surface_range_{0.0, 0.0};  // the surface's least and largest values
  const core::VoPreviewResult* result_ = nullptr;
};

class FrozenVoView : public QWidget {
  Q_OBJECT

 public:
  explicit FrozenVoView(core::ParameterRegistry& registry, QWidget* parent = nullptr);
  ~FrozenVoView() override;

  // The downward frame shown now, or null.
  using FrameSource = std::function<std::shared_ptr<const core::DownwardFrame>()>;
  void setFrameSource(FrameSource source) { frame_source_ = std::move(source); }

  // Holds the pair and runs the visual odometry on it with the registry's `vo.*`.
  void freeze(const core::DownwardFrame& previous, const core::DownwardFrame& current);
  void release();
  bool isFrozen() const { return preview_ != nullptr; }
  bool waitingForSecondFrame() const { return first_ != nullptr; }

  const core::VoPreviewResult& result() const { return result_; }
  std::uint64_t runs() const { return runs_; }

 private:
  void runNow();
  void refresh();
  void pollForSecondFrame();

  core::ParameterRegistry& registry_;
  FrameSource frame_source_;
  FrozenVoCanvas* canvas_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer poll_;
  std::shared_ptr<const core::DownwardFrame> first_;  // waiting for the frame after it
  std::unique_ptr<core::VoPreview> preview_;
  QImage previous_;
  QImage current_;
  core::VoPreviewResult result_;
  std::uint64_t runs_ = 0;
  double last_run_ms_ = 0.0;
  bool run_posted_ = false;
  std::shared_ptr<GuiThreadRelay> relay_;
  int listener_ = 0;
};

}  // namespace tankside::gui
