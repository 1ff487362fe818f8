#pragma once
// The vehicle link's health, per stream: rate, latency from capture to arrival with the clock
// offset taken out (last, mean and maximum over 2 s), gaps by sequence number, out-of-order,
// frames dropped by the latest-only mailboxes, malformed messages and the age of the last
// one; above the table the link's state, the clock offset with its uncertainty, heartbeats,
// losses and reconnections, queue overflows and the last problem. Refreshed 4 times a second.

#include <QTimer>
#include <QWidget>

class QLabel;
class QTableWidget;

namespace tankside::gui {

class StationController;

class LinkHealthPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LinkHealthPanel(StationController& station, QWidget* parent = nullptr);

  QString summaryText() const;
  // The table's cell text for `topic` in column `column` (tests); empty when absent.
  QString cell(const QString& topic, int column) const;
  enum Column { kTopic, kRate, kLatencyLast, kLatencyMean, kLatencyMax, kGaps, kOutOfOrder, kDropped, kMalformed, kAge,
                kColumns };

 public slots:
  void refresh();

 private:
  StationController& station_;
  QLabel* summary_ = nullptr;
  QTableWidget* table_ = nullptr;
  QTimer timer_;
};

}  // namespace tankside::gui
