#include "frozen_vo_view.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>
#include <opencv2/core.hpp>

#include "gui_thread_relay.h"
#include "image_conversion.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::gui {

namespace {

const QColor kTemplateColour(60, 220, 255);
const QColor kMatchColour(90, 255, 120);
const QColor kRefusedColour(255, 180, 60);

// The correlation surface as a colour ramp over its own range (dark blue at its least,
// through green, to yellow at its peak): on a fine texture most of the surface is near 0 and
// an absolute -1..1 ramp shows one flat colour; `range` gets the least and largest values.
QImage surfaceImage(const cv::Mat& surface, std::pair<double, double>& range) {
  if (surface.empty() || surface.type() != CV_32F) return {};
  double least = 0.0;
  double most = 0.0;
  cv::minMaxLoc(surface, &least, &most);
  range = {least, most};
  const double span = most - least > 1e-9 ? most - least : 1.0;
  QImage out(surface.cols, surface.rows, QImage::Format_RGB32);
  for (int y = 0; y < surface.rows; ++y) {
    const float* row = surface.ptr<float>(y);
    auto* line = reinterpret_cast<QRgb*>(out.scanLine(y));
    for (int x = 0; x < surface.cols; ++x) {
      const double t = std::clamp((static_cast<double>(row[x]) - least) / span, 0.0, 1.0);
      line[x] = qRgb(static_cast<int>(255 * t * t), static_cast<int>(255 * std::sqrt(t) * 0.9),
                     static_cast<int>(120 * (1.0 - t)));
    }
  }
  return out;
}

QRect fit(const QSize& image, const QRect& area) {
  const QSize fitted = image.scaled(area.size(), Qt::KeepAspectRatio);
  return QRect(area.left() + (area.width() - fitted.width()) / 2, area.top() + (area.height() - fitted.height()) / 2,
               fitted.width(), fitted.height());
}

}  // namespace

FrozenVoCanvas::FrozenVoCanvas(QWidget* parent) : QWidget(parent) {
  setMinimumSize(360, 120);
  setObjectName("frozen_vo_canvas");
}

void FrozenVoCanvas::setContent(const QImage& previous, const QImage& current, const core::VoPreviewResult* result) {
  previous_ = previous;
  current_ = current;
  result_ = result;
  surface_ = result != nullptr && result->error.empty() ? surfaceImage(result->diagnostics.surface, surface_range_)
                                                        : QImage();
  update();
}

void FrozenVoCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(18, 20, 24));
  if (previous_.isNull()) {
    p.setPen(QColor(150, 155, 165));
    p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
               tr("No frozen pair.\nFreeze two downward frames to tune vo.* on them."));
    return;
  }
  const int third = width() / 3;
  const QRect areas[3] = {QRect(0, 18, third - 4, height() - 18), QRect(third, 18, third - 4, height() - 18),
                          QRect(2 * third, 18, width() - 2 * third, height() - 18)};
  const QString titles[3] = {
      tr("previous: template"), tr("current: match"),
      surface_.isNull() ? tr("correlation (eq. 12)")
                        : tr("correlation %1 .. %2").arg(surface_range_.first, 0, 'f', 2).arg(surface_range_.second, 0, 'f', 2)};
  p.setPen(QColor(230, 235, 240));
  for (int i = 0; i < 3; ++i) p.drawText(QRect(areas[i].left(), 0, areas[i].width(), 18), Qt::AlignCenter, titles[i]);
  const QRect a = fit(previous_.size(), areas[0]);
  const QRect b = fit(current_.size(), areas[1]);
  p.drawImage(a, previous_);
  p.drawImage(b, current_);
  if (result_ == nullptr || !result_->error.empty()) return;
  const core::ShiftDiagnostics& d = result_->diagnostics;
  const double f = d.resample_factor;
  const double sa = static_cast<double>(a.width()) / previous_.width();
  const double sb = static_cast<double>(b.width()) / current_.width();
  const QRectF templ(d.template_rect.x * f, d.template_rect.y * f, d.template_rect.width * f, d.template_rect.height * f);
  p.setPen(QPen(kTemplateColour, 2));
  p.drawRect(QRectF(a.left() + templ.x() * sa, a.top() + templ.y() * sa, templ.width() * sa, templ.height() * sa));
  // Where the template's floor was found: the template moved by the shift.
  const QRectF match = templ.translated(result_->shift.du_px, result_->shift.dv_px);
  p.setPen(QPen(result_->shift.valid ? kMatchColour : kRefusedColour, 2));
  p.drawRect(QRectF(b.left() + match.x() * sb, b.top() + match.y() * sb, match.width() * sb, match.height() * sb));
  if (!surface_.isNull()) {
    const QRect c = fit(surface_.size(), areas[2]);
    p.drawImage(c, surface_);
    const double sc = static_cast<double>(c.width()) / surface_.width();
    p.setPen(QPen(Qt::white, 2));
    const QPointF peak(c.left() + (d.peak.x + 0.5) * sc, c.top() + (d.peak.y + 0.5) * sc);
    p.drawEllipse(peak, 6.0, 6.0);
  }
}

FrozenVoView::FrozenVoView(core::ParameterRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry), relay_(std::make_shared<GuiThreadRelay>(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* buttons = new QHBoxLayout();
  auto* freeze_button = new QPushButton(tr("Freeze pair"), this);
  freeze_button->setObjectName("freeze_downward");
  freeze_button->setToolTip(tr("Hold the downward frame shown now and the next one; every vo.* edit re-runs the "
                               "visual odometry on the pair"));
  auto* release_button = new QPushButton(tr("Release"), this);
  buttons->addWidget(freeze_button);
  buttons->addWidget(release_button);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  canvas_ = new FrozenVoCanvas(this);
  layout->addWidget(canvas_, 1);
  status_ = new QLabel(tr("Nothing frozen."), this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  connect(freeze_button, &QPushButton::clicked, this, [this] {
    first_ = frame_source_ ? frame_source_() : nullptr;
    if (!first_) {
      status_->setText(tr("No downward picture to freeze yet."));
      return;
    }
    status_->setText(tr("Waiting for the next downward frame (play or step)..."));
    poll_.start();
  });
  connect(release_button, &QPushButton::clicked, this, &FrozenVoView::release);
  poll_.setInterval(30);
  connect(&poll_, &QTimer::timeout, this, &FrozenVoView::pollForSecondFrame);

  std::weak_ptr<GuiThreadRelay> relay = relay_;
  listener_ = registry_.addListener([this, relay](const std::string& name, const core::ParameterValue&) {
    if (name.rfind("vo.", 0) != 0) return;
    if (auto r = relay.lock()) {
      r->post([this] {
        if (run_posted_ || !preview_) return;
        run_posted_ = true;
        QMetaObject::invokeMethod(this, [this] { runNow(); }, Qt::QueuedConnection);
      });
    }
  });
}

FrozenVoView::~FrozenVoView() {
  registry_.removeListener(listener_);
  relay_->detach();
}

void FrozenVoView::pollForSecondFrame() {
  if (!first_ || !frame_source_) {
    poll_.stop();
    return;
  }
  const std::shared_ptr<const core::DownwardFrame> next = frame_source_();
  if (!next || next == first_ || next->header.capture <= first_->header.capture) return;
  poll_.stop();
  const std::shared_ptr<const core::DownwardFrame> previous = std::move(first_);
  first_.reset();
  freeze(*previous, *next);
}

void FrozenVoView::freeze(const core::DownwardFrame& previous, const core::DownwardFrame& current) {
  previous_ = toQImage(previous.image);
  current_ = toQImage(current.image);
  preview_ = std::make_unique<core::VoPreview>(previous.image.clone(), current.image.clone());
  runNow();
}

void FrozenVoView::release() {
  poll_.stop();
  first_.reset();
  preview_.reset();
  previous_ = current_ = QImage();
  result_ = core::VoPreviewResult{};
  refresh();
}

void FrozenVoView::runNow() {
  run_posted_ = false;
  if (!preview_) return;
  const auto begin = std::chrono::steady_clock::now();
  try {
    result_ = preview_->run(core::voOptionsFrom(*registry_.snapshot()));
  } catch (const std::invalid_argument& e) {
    result_ = core::VoPreviewResult{};
    result_.error = e.what();
  }
  last_run_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
  ++runs_;
  refresh();
}

void FrozenVoView::refresh() {
  if (!preview_) {
    canvas_->setContent({}, {}, nullptr);
    if (!first_) status_->setText(tr("Nothing frozen."));
    return;
  }
  canvas_->setContent(previous_, current_, &result_);
  if (!result_.error.empty()) {
    status_->setText(tr("Refused: %1").arg(QString::fromStdString(result_.error)));
    return;
  }
  const core::ShiftEstimate& s = result_.shift;
  QString text = tr("vo.method=%1  du %2 px  dv %3 px  score %4  peak ratio %5  (%6 ms)")
                     .arg(QString::fromUtf8(core::voMethodName(result_.options.method)))
                     .arg(s.du_px, 0, 'f', 2)
                     .arg(s.dv_px, 0, 'f', 2)
                     .arg(s.score, 0, 'f', 3)
                     .arg(s.peak_ratio, 0, 'f', 2)
                     .arg(last_run_ms_, 0, 'f', 1);
  if (!s.valid) text += tr("  refused: %1").arg(QString::fromStdString(s.reason));
  status_->setText(text);
}

}  // namespace tankside::gui
