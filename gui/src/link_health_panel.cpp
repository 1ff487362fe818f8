#include "link_health_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "station_controller.h"

namespace tankside::gui {

namespace {

constexpr int kRefreshMs = 250;

QString number(double v, int decimals) { return QString::number(v, 'f', decimals); }

}  // namespace

LinkHealthPanel::LinkHealthPanel(StationController& station, QWidget* parent) : QWidget(parent), station_(station) {
  auto* layout = new QVBoxLayout(this);
  summary_ = new QLabel(this);
  summary_->setObjectName("link_summary");
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  table_ = new QTableWidget(0, kColumns, this);
  table_->setObjectName("link_streams");
  table_->setHorizontalHeaderLabels({tr("topic"), tr("rate Hz"), tr("latency ms"), tr("mean ms"), tr("max ms"),
                                     tr("gaps"), tr("out of order"), tr("dropped"), tr("malformed"), tr("age s")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setFocusPolicy(Qt::NoFocus);
  layout->addWidget(summary_);
  layout->addWidget(table_, 1);
  timer_.setInterval(kRefreshMs);
  connect(&timer_, &QTimer::timeout, this, &LinkHealthPanel::refresh);
  connect(&station_, &StationController::vehicleLinkChanged, this, &LinkHealthPanel::refresh);
  timer_.start();
  refresh();
}

QString LinkHealthPanel::summaryText() const { return summary_->text(); }

QString LinkHealthPanel::cell(const QString& topic, int column) const {
  for (int row = 0; row < table_->rowCount(); ++row) {
    if (table_->item(row, kTopic) != nullptr && table_->item(row, kTopic)->text() == topic) {
      return table_->item(row, column) != nullptr ? table_->item(row, column)->text() : QString();
    }
  }
  return {};
}

void LinkHealthPanel::refresh() {
  const net::VehicleLink* link = station_.vehicleLink();
  if (link == nullptr) {
    summary_->setText(tr("No vehicle link (tankside --connect HOST:PORT watches one)."));
    table_->setRowCount(0);
    return;
  }
  const net::LinkHealth h = link->health();
  QString state;
  if (h.connected) {
    state = tr("<b style='color:#3fbf5f'>connected</b> to '%1'").arg(QString::fromStdString(h.vehicle_name));
  } else if (h.heartbeats == 0) {
    state = tr("<b style='color:#e8b04a'>waiting</b>: nothing heard yet");
  } else {
    state = tr("<b style='color:#e05050'>LOST</b>: last heartbeat %1 s ago").arg(h.heartbeat_age_s, 0, 'f', 1);
  }
  QString clock = tr("clock offset: not estimated yet");
  if (h.clock) {
    clock = tr("clock offset (vehicle - station) %1 ms +- %2 ms (%3 samples)")
                .arg(static_cast<double>(h.clock->offset_ns) * 1e-6, 0, 'f', 2)
                .arg(static_cast<double>(h.clock->uncertainty_ns) * 1e-6, 0, 'f', 2)
                .arg(h.clock->samples);
  }
  QString malformed = tr("%1 malformed").arg(h.malformed);
  if (!h.malformed_by_kind.empty()) {
    QStringList kinds;
    for (const auto& [kind, n] : h.malformed_by_kind) kinds << QStringLiteral("%1 %2").arg(n).arg(QString::fromStdString(kind));
    malformed += " (" + kinds.join(", ") + ")";
  }
  const QString heartbeat_age = h.heartbeat_age_s < 0.0 ? QStringLiteral("-") : number(h.heartbeat_age_s, 2);
  QString text = tr("%1 at %2<br>%3<br>heartbeats %4 (age %5 s), losses %6, reconnections %7, vehicle restarts %8<br>"
                    "%9, frames dropped %10, queue overflows %11 events / %12 acks, requests unsent %13")
                     .arg(state, QString::fromStdString(h.endpoint), clock)
                     .arg(h.heartbeats)
                     .arg(heartbeat_age)
                     .arg(h.link_losses)
                     .arg(h.reconnections)
                     .arg(h.vehicle_restarts)
                     .arg(malformed)
                     .arg(h.frames_dropped)
                     .arg(h.event_queue_overflows)
                     .arg(h.ack_queue_overflows)
                     .arg(h.requests_unsent);
  if (const auto d = link->description()) {
    text += d->outline_size() > 0 ? tr("<br>tank: outline from the vehicle (%1 polygons)").arg(d->outline_size())
                                  : tr("<br>tank: unknown (the vehicle describes no outline)");
  }
  if (!h.last_problem.empty()) {
    text += tr("<br>last problem: %1").arg(QString::fromStdString(h.last_problem).toHtmlEscaped());
  }
  summary_->setText(text);
  table_->setRowCount(static_cast<int>(h.streams.size()));
  int row = 0;
  for (const net::StreamStats& s : h.streams) {
    const QStringList cells = {QString::fromStdString(s.topic),     number(s.rate_hz, 1),
                               number(s.latency_last_ms, 1),        number(s.latency_mean_ms, 1),
                               number(s.latency_max_ms, 1),         QString::number(s.gaps),
                               QString::number(s.out_of_order),     QString::number(s.dropped),
                               QString::number(s.malformed),        s.age_s < 0.0 ? QStringLiteral("-") : number(s.age_s, 2)};
    for (int c = 0; c < kColumns; ++c) {
      QTableWidgetItem* item = table_->item(row, c);
      if (item == nullptr) {
        item = new QTableWidgetItem;
        if (c != kTopic) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        table_->setItem(row, c, item);
      }
      item->setText(cells[c]);
    }
    ++row;
  }
}

}  // namespace tankside::gui
