#include "record_control.h"

#include <QDateTime>
#include <QDir>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QShortcut>
#include <QStandardPaths>
#include <QVBoxLayout>

#include "station_controller.h"
#include "tankside/net/link_statistics.h"
#include "tankside/net/vehicle_link.h"

namespace tankside::gui {

namespace {

constexpr int kRefreshMs = 500;

QString bytesText(std::uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  if (b >= 1e9) return QString::number(b / 1e9, 'f', 2) + " GB";
  if (b >= 1e6) return QString::number(b / 1e6, 'f', 1) + " MB";
  return QString::number(b / 1e3, 'f', 0) + " kB";
}

QString durationText(double s) {
  const auto whole = static_cast<long long>(s);
  return QString::asprintf("%lld:%02lld:%02lld", whole / 3600, (whole / 60) % 60, whole % 60);
}

}  // namespace

RecordControl::RecordControl(StationController& station, std::shared_ptr<net::LinkRecorder> recorder,
                             core::Logger& logger, QWidget* window, QWidget* parent, core::ParameterRegistry* parameters)
    : QWidget(parent), station_(station), recorder_(std::move(recorder)), logger_(logger), parameters_(parameters) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  record_ = new QPushButton(tr("Record"), this);
  record_->setObjectName("record_button");
  record_->setFocusPolicy(Qt::NoFocus);
  directory_ = new QLineEdit(this);
  directory_->setObjectName("record_directory");
  QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  if (documents.isEmpty()) documents = QDir::homePath();
  directory_->setText(QDir(documents).filePath("tankside-missions"));
  directory_->setToolTip(tr("Where the mission logs go (created when needed)"));
  top->addWidget(record_);
  top->addWidget(directory_, 1);
  status_ = new QLabel(this);
  status_->setObjectName("record_status");
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* marks = new QHBoxLayout;
  note_ = new QLineEdit(this);
  note_->setObjectName("bookmark_note");
  note_->setPlaceholderText(tr("note for the next bookmark (optional)"));
  bookmark_ = new QPushButton(tr("Bookmark (Ctrl+B)"), this);
  bookmark_->setObjectName("bookmark_button");
  bookmark_->setFocusPolicy(Qt::NoFocus);
  marks->addWidget(note_, 1);
  marks->addWidget(bookmark_);
  message_ = new QLabel(this);
  message_->setObjectName("record_message");
  message_->setWordWrap(true);
  layout->addLayout(top);
  layout->addWidget(status_);
  layout->addLayout(marks);
  layout->addWidget(message_);
  layout->addStretch(1);

  connect(record_, &QPushButton::clicked, this, [this] {
    if (recorder_->recording()) {
      stopRecording();
    } else {
      startRecording();
    }
  });
  connect(bookmark_, &QPushButton::clicked, this, [this] { addBookmark(); });
  connect(note_, &QLineEdit::returnPressed, this, [this] { addBookmark(); });
  auto* shortcut = new QShortcut(QKeySequence(QStringLiteral("Ctrl+B")), window != nullptr ? window : this);
  shortcut->setContext(Qt::WindowShortcut);
  connect(shortcut, &QShortcut::activated, this, [this] { addBookmark(); });
  // A recording belongs to the link it records: it closes when the link goes.
  connect(&station_, &StationController::vehicleLinkChanged, this, [this] {
    if (recorder_->recording()) stopRecording();
    refresh();
  });
  timer_.setInterval(kRefreshMs);
  connect(&timer_, &QTimer::timeout, this, &RecordControl::refresh);
  timer_.start();
  refresh();
}

RecordControl::~RecordControl() {
  if (recorder_->recording()) recorder_->stop();
}

void RecordControl::setDirectory(const QString& directory) { directory_->setText(directory); }
QString RecordControl::statusText() const { return status_->text(); }
QString RecordControl::messageText() const { return message_->text(); }

void RecordControl::say(const QString& text, bool problem) {
  message_->setText(text);
  message_->setStyleSheet(problem ? "color: #e8b04a;" : "");
  if (problem) {
    logger_.warning("record", text.toStdString());
  } else {
    logger_.info("record", text.toStdString());
  }
}

QString RecordControl::startRecording() {
  const net::VehicleLink* link = station_.vehicleLink();
  QString why;
  if (link == nullptr) {
    why = tr("nothing to record: the station records a live vehicle (tankside --connect HOST:PORT)");
  } else if (!link->description()) {
    why = tr("not recording yet: the vehicle at %1 has not described itself")
              .arg(QString::fromStdString(link->health().endpoint));
  } else if (recorder_->recording()) {
    return {};
  }
  if (why.isEmpty()) {
    const QString directory = directory_->text().trimmed();
    if (directory.isEmpty() || !QDir().mkpath(directory)) {
      why = tr("cannot create the directory '%1'").arg(directory);
    } else {
      const QString path =
          QDir(directory).filePath(QStringLiteral("mission-%1.mcap")
                                       .arg(QDateTime::currentDateTimeUtc().toString("yyyyMMdd-HHmmss-zzz")));
      try {
        recorder_->start(path.toStdString(), *link, {}, parameters_);
        bookmarks_ = 0;
        statistics_from_ = link->health();
        statistics_at_ = std::chrono::steady_clock::now();
        say(tr("recording to %1").arg(path), false);
      } catch (const std::exception& e) {
        why = tr("cannot record to %1: %2").arg(path, QString::fromStdString(e.what()));
      }
    }
  }
  if (!why.isEmpty()) say(why, true);
  refresh();
  return why;
}

QString RecordControl::stopRecording() {
  if (!recorder_->recording()) return tr("not recording");
  statistics_from_.reset();
  const net::RecordingStatus s = recorder_->stop();
  QString text = tr("closed %1: %2 messages, %3 bookmarks, %4")
                     .arg(s.files.empty() ? QString() : QString::fromStdString(s.files.back()))
                     .arg(s.messages)
                     .arg(s.bookmarks)
                     .arg(bytesText(s.bytes));
  if (s.queue_overflows > 0) text += tr("; %1 messages lost (the disk was too slow)").arg(s.queue_overflows);
  say(text, s.queue_overflows > 0);
  refresh();
  return {};
}

QString RecordControl::addBookmark() {
  const QString note = note_->text().trimmed();
  const core::Stamp now = core::Stamp::fromNanoseconds(net::VehicleLink::nowNs());
  const QString label = tr("bookmark %1").arg(bookmarks_ + 1);
  if (!recorder_->bookmark(now, label.toStdString(), note.toStdString())) {
    const QString why = tr("bookmark not stored: bookmarks go into the recording, and nothing is recorded now");
    say(why, true);
    return why;
  }
  ++bookmarks_;
  note_->clear();
  say(note.isEmpty() ? tr("%1 stored").arg(label) : tr("%1 stored: %2").arg(label, note), false);
  refresh();
  return {};
}

void RecordControl::refresh() {
  // Once a second while recording, the link's health over that second goes into the log.
  const net::VehicleLink* link = station_.vehicleLink();
  const auto now = std::chrono::steady_clock::now();
  if (recorder_->recording() && link != nullptr && statistics_from_ && now - statistics_at_ >= std::chrono::seconds(1)) {
    const net::LinkHealth health = link->health();
    recorder_->linkStatistics(net::linkStatisticsBetween(*statistics_from_, health,
                                                         std::chrono::duration<double>(now - statistics_at_).count(),
                                                         net::VehicleLink::nowNs()));
    statistics_from_ = health;
    statistics_at_ = now;
  }
  const net::RecordingStatus s = recorder_->status();
  record_->setText(s.recording ? tr("Stop recording") : tr("Record"));
  record_->setStyleSheet(s.recording ? "background: #a01818; color: white; font-weight: bold;" : "");
  record_->setEnabled(s.recording || station_.vehicleLink() != nullptr);
  directory_->setEnabled(!s.recording);
  if (!s.recording) {
    status_->setText(s.files.empty() ? tr("Not recording.") : tr("Not recording; last: %1 (%2, %3)")
                                                                  .arg(QString::fromStdString(s.files.back()))
                                                                  .arg(bytesText(s.bytes))
                                                                  .arg(durationText(s.duration_s)));
    return;
  }
  QString text = tr("<b style='color:#e05050'>REC</b> %1<br>%2, %3, %4 messages, %5 bookmarks, %6 parameter "
                    "changes, %7 free on the disk")
                     .arg(QString::fromStdString(s.files.empty() ? std::string() : s.files.back()).toHtmlEscaped())
                     .arg(bytesText(s.bytes))
                     .arg(durationText(s.duration_s))
                     .arg(s.messages)
                     .arg(s.bookmarks)
                     .arg(s.parameter_changes)
                     .arg(bytesText(s.free_bytes));
  if (s.queue_overflows > 0) text += tr("<br>%1 messages lost: the disk is too slow").arg(s.queue_overflows);
  if (!s.stop_reason.empty()) text += tr("<br>stopped: %1").arg(QString::fromStdString(s.stop_reason).toHtmlEscaped());
  status_->setText(text);
}

}  // namespace tankside::gui
