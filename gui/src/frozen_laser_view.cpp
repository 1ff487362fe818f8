#include "frozen_laser_view.h"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QHelpEvent>
#include <QLabel>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QToolTip>
#include <QVBoxLayout>

#include "gui_thread_relay.h"
#include "image_conversion.h"
#include "text_layout.h"
#include "time_text.h"
#include "tankside/core/laser/laser_parameters.h"

namespace tankside::gui {

namespace {

const QColor kColumnColour(200, 200, 210, 90);
const QColor kUpperColour(60, 220, 255);
const QColor kLowerColour(255, 80, 220);
const QColor kUngroupedColour(190, 190, 190);
const QColor kValidColour(90, 255, 120);
const QColor kRefusedColour(255, 180, 60);

}  // namespace

FrozenLaserCanvas::FrozenLaserCanvas(QWidget* parent) : QWidget(parent) {
  // Small enough that the window fits a 1400 x 900 screen with every dock shown.
  setMinimumSize(240, 150);
  setObjectName("frozen_laser_canvas");
}

void FrozenLaserCanvas::setContent(const QImage& image, const core::LaserPreviewResult* result, QString caption) {
  image_ = image;
  result_ = result;
  caption_ = std::move(caption);
  update();
}

void FrozenLaserCanvas::setLayers(Layers layers) {
  layers_ = layers;
  update();
}

QRect FrozenLaserCanvas::pictureRect() const {
  const QSize fitted = image_.size().scaled(size(), Qt::KeepAspectRatio);
  return {QPoint((width() - fitted.width()) / 2, (height() - fitted.height()) / 2), fitted};
}

QFont FrozenLaserCanvas::labelFont() const {
  QFont small = font();
  small.setPointSizeF(std::max(6.0, small.pointSizeF() * 0.8));
  return small;
}

std::vector<std::optional<QRectF>> FrozenLaserCanvas::depthLabelRects() const {
  if (image_.isNull() || result_ == nullptr || !result_->error.empty()) return {};
  const QRect target = pictureRect();
  const double sx = static_cast<double>(target.width()) / image_.width();
  const double sy = static_cast<double>(target.height()) / image_.height();
  const QFontMetricsF metrics(labelFont());
  const double h = metrics.height();
  // Upright text in rows below the segment's label point (and, where those are full, above
  // it): neighbours take alternate rows, and a label with no free row is left to its tooltip.
  std::vector<LabelCandidates> labels;
  for (const auto& s : result_->overlay.segments) {
    const QPointF at(target.left() + (s.label_at.u + 0.5) * sx, target.top() + (s.label_at.v + 0.5) * sy);
    const QSizeF size(metrics.horizontalAdvance(QString::fromStdString(s.label)) + 4.0, h);
    LabelCandidates c;
    for (int row = 0; row < 4; ++row) c.places.emplace_back(QPointF(at.x() - size.width() / 2, at.y() + row * h), size);
    for (int row = 1; row <= 2; ++row) {
      c.places.emplace_back(QPointF(at.x() - size.width() / 2, at.y() - row * h), size);
    }
    labels.push_back(std::move(c));
  }
  // The caption's row at the top stays clear.
  return placeLabels(labels, QRectF(target).adjusted(0, 22, 0, 0));
}

QString FrozenLaserCanvas::segmentTextAt(const QPoint& at) const {
  if (image_.isNull() || result_ == nullptr || !result_->error.empty() || result_->overlay.segments.empty()) return {};
  const QRect target = pictureRect();
  if (!target.contains(at)) return {};
  const double sx = static_cast<double>(target.width()) / image_.width();
  const auto& segments = result_->overlay.segments;
  const auto nearest = std::min_element(segments.begin(), segments.end(), [&](const auto& a, const auto& b) {
    return std::abs(target.left() + (a.label_at.u + 0.5) * sx - at.x()) <
           std::abs(target.left() + (b.label_at.u + 0.5) * sx - at.x());
  });
  return tr("segment %1: %2").arg(nearest->index).arg(QString::fromStdString(nearest->label));
}

bool FrozenLaserCanvas::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(e);
    const QString text = segmentTextAt(help->pos());
    if (text.isEmpty()) {
      QToolTip::hideText();
      e->ignore();
    } else {
      QToolTip::showText(help->globalPos(), text, this);
    }
    return true;
  }
  return QWidget::event(e);
}

void FrozenLaserCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(18, 20, 24));
  if (image_.isNull()) {
    p.setPen(QColor(150, 155, 165));
    p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
               tr("No frozen frame.\nFreeze the forward picture to tune laser.* on it."));
    ++paints_;
    emit painted();
    return;
  }
  const QRect target = pictureRect();
  p.setRenderHint(QPainter::SmoothPixmapTransform);
  p.drawImage(target, image_);
  const double sx = static_cast<double>(target.width()) / image_.width();
  const double sy = static_cast<double>(target.height()) / image_.height();
  const auto at = [&](const core::PicturePoint& q) {
    return QPointF(target.left() + (q.u + 0.5) * sx, target.top() + (q.v + 0.5) * sy);
  };
  const auto polyline = [&](const std::vector<core::PicturePoint>& points) {
    QPainterPath path;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i == 0) {
        path.moveTo(at(points[i]));
      } else {
        path.lineTo(at(points[i]));
      }
    }
    return path;
  };
  p.setRenderHint(QPainter::Antialiasing);
  if (result_ != nullptr && result_->error.empty()) {
    const core::LaserOverlayGeometry& g = result_->overlay;
    if (layers_.columns) {
      p.setPen(QPen(kColumnColour, 1));
      for (const auto& column : g.columns) p.drawPath(polyline(column));
    }
    if (layers_.lines) {
      for (const auto& s : g.segments) {
        if (s.upper.empty()) continue;
        p.setPen(QPen(s.validity == core::SegmentValidity::kValid ? kValidColour : kRefusedColour, 2));
        p.drawPath(polyline(s.upper));
        p.drawPath(polyline(s.lower));
      }
    }
    if (layers_.maxima) {
      p.setPen(Qt::NoPen);
      for (const auto& m : g.maxima) {
        p.setBrush(m.group == 0 ? kUpperColour : m.group == 1 ? kLowerColour : kUngroupedColour);
        p.drawEllipse(at(m.at), 2.5, 2.5);
      }
      p.setBrush(Qt::NoBrush);
    }
    if (layers_.labels) {
      p.setFont(labelFont());
      const std::vector<std::optional<QRectF>> placed = depthLabelRects();
      for (std::size_t i = 0; i < g.segments.size() && i < placed.size(); ++i) {
        if (!placed[i]) continue;
        const auto& s = g.segments[i];
        p.fillRect(*placed[i], QColor(0, 0, 0, 120));
        p.setPen(s.validity == core::SegmentValidity::kValid ? kValidColour : kRefusedColour);
        p.drawText(*placed[i], Qt::AlignCenter, QString::fromStdString(s.label));
      }
      p.setFont(font());
    }
  }
  p.setPen(QColor(230, 235, 240));
  p.fillRect(QRect(target.left(), target.top(), target.width(), 20), QColor(0, 0, 0, 140));
  p.drawText(target.adjusted(6, 2, -6, -2), Qt::AlignLeft | Qt::AlignTop, caption_);
  if (result_ != nullptr && !result_->error.empty()) {
    p.setPen(QColor(255, 110, 100));
    p.drawText(target.adjusted(8, 24, -8, -8), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap,
               QString::fromStdString(result_->error));
  }
  ++paints_;
  emit painted();
}

FrozenLaserView::FrozenLaserView(core::ParameterRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry), relay_(std::make_shared<GuiThreadRelay>(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* layers = new QHBoxLayout();
  auto* freeze_button = new QPushButton(tr("Freeze"), this);
  freeze_button->setObjectName("freeze_forward");
  freeze_button->setToolTip(tr("Hold the forward picture shown now; every laser.* edit re-runs the rangefinder on it"));
  auto* release_button = new QPushButton(tr("Release"), this);
  layers->addWidget(freeze_button);
  layers->addWidget(release_button);
  connect(freeze_button, &QPushButton::clicked, this, [this] {
    if (!frame_source_) return;
    if (auto shown = frame_source_()) {
      freeze(shown->first, shown->second);
    } else {
      status_->setText(tr("No forward picture to freeze yet."));
    }
  });
  connect(release_button, &QPushButton::clicked, this, &FrozenLaserView::release);
  columns_ = new QCheckBox(tr("columns"), this);
  maxima_ = new QCheckBox(tr("maxima"), this);
  lines_ = new QCheckBox(tr("fitted lines"), this);
  labels_ = new QCheckBox(tr("depth / reason"), this);
  for (QCheckBox* box : {columns_, maxima_, lines_, labels_}) {
    box->setChecked(true);
    layers->addWidget(box);
    connect(box, &QCheckBox::toggled, this, [this] {
      canvas_->setLayers({columns_->isChecked(), maxima_->isChecked(), lines_->isChecked(), labels_->isChecked()});
    });
  }
  layers->addStretch(1);
  layout->addLayout(layers);
  canvas_ = new FrozenLaserCanvas(this);
  layout->addWidget(canvas_, 1);
  status_ = new QLabel(this);
  status_->setObjectName("frozen_laser_status");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  connect(canvas_, &FrozenLaserCanvas::painted, this, [this] {
    if (edit_time_) {
      last_edit_to_overlay_ms_ =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - *edit_time_).count();
      edit_time_.reset();
    }
  });
  refreshCanvas();

  // A `laser.*` change (on any thread) re-runs the rangefinder on the GUI thread, once for a
  // burst of changes (a preset).
  std::weak_ptr<GuiThreadRelay> relay = relay_;
  listener_ = registry_.addListener([this, relay](const std::string& name, const core::ParameterValue&) {
    if (name.rfind("laser.", 0) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (auto r = relay.lock()) {
      r->post([this, now] {
        if (!edit_time_) edit_time_ = now;
        if (run_posted_ || !preview_) return;
        run_posted_ = true;
        QMetaObject::invokeMethod(this, [this] { runNow(); }, Qt::QueuedConnection);
      });
    }
  });
}

FrozenLaserView::~FrozenLaserView() {
  registry_.removeListener(listener_);
  relay_->detach();
}

void FrozenLaserView::freeze(const core::ForwardFrame& frame, const core::CameraModel& camera) {
  image_ = toQImage(frame.image_bgr);
  stamp_ = frame.header.capture;
  preview_ = std::make_unique<core::LaserPreview>(camera, frame.image_bgr.clone());
  edit_time_.reset();
  runNow();
}

void FrozenLaserView::setTimeOrigin(core::Stamp origin) {
  time_origin_ = origin;
  if (preview_) refreshCanvas();
}

void FrozenLaserView::release() {
  preview_.reset();
  image_ = QImage();
  result_ = core::LaserPreviewResult{};
  refreshCanvas();
}

void FrozenLaserView::runNow() {
  run_posted_ = false;
  if (!preview_) return;
  const auto begin = std::chrono::steady_clock::now();
  try {
    result_ = preview_->run(core::laserOptionsFrom(*registry_.snapshot()));
  } catch (const std::invalid_argument& e) {
    // The values do not fit together (each alone passed the registry): shown, nothing drawn.
    result_ = core::LaserPreviewResult{};
    result_.error = e.what();
  }
  last_run_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
  ++runs_;
  refreshCanvas();
  emit rerun();
}

void FrozenLaserView::refreshCanvas() {
  if (!preview_) {
    canvas_->setContent({}, nullptr, {});
    status_->setText(tr("Nothing frozen."));
    return;
  }
  QString caption = tr("frozen t = %1  laser.method=%2  %3/%4 segments valid  rangefinder %5 ms")
                        .arg(timeText(stamp_, time_origin_))
                        .arg(QString::fromUtf8(core::laserMethodName(result_.options.method)))
                        .arg(result_.scan.validCount())
                        .arg(result_.scan.segments.size())
                        .arg(last_run_ms_, 0, 'f', 1);
  canvas_->setContent(image_, &result_, caption);
  QString status;
  if (!result_.error.empty()) {
    status = tr("Refused: %1").arg(QString::fromStdString(result_.error));
  } else {
    status = tr("%1 columns, %2 maxima; edit to overlay %3")
                 .arg(result_.overlay.columns.size())
                 .arg(result_.overlay.maxima.size())
                 .arg(last_edit_to_overlay_ms_ ? QString::number(*last_edit_to_overlay_ms_, 'f', 1) + " ms"
                                               : tr("(no edit yet)"));
  }
  status_->setText(status);
}

}  // namespace tankside::gui
