#pragma once
// The log dock: records from the process logger, from any thread, shown on the GUI thread
// with their level colour, filterable by level, capped to the newest records.

#include <deque>
#include <memory>

#include <QWidget>

#include "tankside/core/logging/logger.h"

class QComboBox;
class QPlainTextEdit;

namespace tankside::gui {

class GuiThreadRelay;

class LogPanel : public QWidget {
  Q_OBJECT

 public:
  // Adds a sink to `logger` for the panel's lifetime.
  explicit LogPanel(core::Logger& logger, QWidget* parent = nullptr);
  ~LogPanel() override;

  std::size_t recordCount() const { return records_.size(); }
  QString visibleText() const;

 signals:
  // A warning or error arrived (the status bar shows the latest).
  void problemLogged(const QString& line);

 private:
  void append(const core::LogRecord& record);
  void redraw();
  void appendLine(const core::LogRecord& record);

  class Sink;
  core::Logger& logger_;
  std::shared_ptr<GuiThreadRelay> relay_;
  std::shared_ptr<Sink> sink_;
  QComboBox* level_ = nullptr;
  QPlainTextEdit* text_ = nullptr;
  std::deque<core::LogRecord> records_;
  static constexpr std::size_t kMaxRecords = 5000;
};

}  // namespace tankside::gui
