#pragma once
// Records the live vehicle into a mission log from the station: a Record button, the file's
// size, the recording's duration and the free disk space, refreshed twice a second; and
// bookmarks (Ctrl+B anywhere in the window, or the Bookmark button) with the note typed
// beside it, stored in the log on /station/bookmark. The recorder (net/link_recorder.h)
// copies what the link receives, byte for byte, on a thread of its own.

#include <chrono>
#include <memory>
#include <optional>

#include <QString>
#include <QTimer>
#include <QWidget>

#include "tankside/core/logging/logger.h"
#include "tankside/net/link_recorder.h"
#include "tankside/net/vehicle_link.h"

class QLabel;
class QLineEdit;
class QPushButton;

namespace tankside::gui {

class StationController;

class RecordControl : public QWidget {
  Q_OBJECT

 public:
  // `recorder` is the one the station controller's link tap feeds; `window` gets the
  // bookmark shortcut. A recording holds every change of `parameters` (null: none), and the
  // link's health once a second.
  RecordControl(StationController& station, std::shared_ptr<net::LinkRecorder> recorder, core::Logger& logger,
                QWidget* window, QWidget* parent = nullptr, core::ParameterRegistry* parameters = nullptr);
  ~RecordControl() override;

  // Each returns an empty string, or why not (also shown in the panel).
  QString startRecording();
  QString stopRecording();
  // A bookmark now, with the note typed in the panel (cleared after).
  QString addBookmark();

  void setDirectory(const QString& directory);
  QString statusText() const;
  QString messageText() const;
  QLineEdit* noteEdit() const { return note_; }
  QPushButton* recordButton() const { return record_; }
  const net::LinkRecorder& recorder() const { return *recorder_; }

 public slots:
  void refresh();

 private:
  void say(const QString& text, bool problem);

  StationController& station_;
  std::shared_ptr<net::LinkRecorder> recorder_;
  core::Logger& logger_;
  QPushButton* record_ = nullptr;
  QLineEdit* directory_ = nullptr;
  QLabel* status_ = nullptr;
  QLineEdit* note_ = nullptr;
  QPushButton* bookmark_ = nullptr;
  QLabel* message_ = nullptr;
  QTimer timer_;
  int bookmarks_ = 0;
  core::ParameterRegistry* parameters_ = nullptr;
  // The link's health at the last /station/link_statistics record, and when.
  std::optional<net::LinkHealth> statistics_from_;
  std::chrono::steady_clock::time_point statistics_at_{};
};

}  // namespace tankside::gui
