#include "log_panel.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "gui_thread_relay.h"

namespace tankside::gui {

class LogPanel::Sink : public core::LogSink {
 public:
  LogPanel* panel = nullptr;
  std::weak_ptr<GuiThreadRelay> relay;

  void write(const core::LogRecord& record) override {
    if (auto r = relay.lock()) {
      LogPanel* target = panel;
      r->post([target, record] { target->append(record); });
    }
  }
};

LogPanel::LogPanel(core::Logger& logger, QWidget* parent)
    : QWidget(parent), logger_(logger), relay_(std::make_shared<GuiThreadRelay>(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* bar = new QHBoxLayout();
  bar->addWidget(new QLabel(tr("Show"), this));
  level_ = new QComboBox(this);
  for (const auto level : {core::LogLevel::kDebug, core::LogLevel::kInfo,
                           core::LogLevel::kWarning, core::LogLevel::kError}) {
    level_->addItem(QString::fromUtf8(core::logLevelName(level)), static_cast<int>(level));
  }
  level_->setCurrentIndex(1);
  bar->addWidget(level_);
  bar->addStretch(1);
  auto* clear = new QPushButton(tr("Clear"), this);
  bar->addWidget(clear);
  layout->addLayout(bar);

  text_ = new QPlainTextEdit(this);
  text_->setReadOnly(true);
  text_->setMaximumBlockCount(static_cast<int>(kMaxRecords));
  text_->setFont(QFont(QStringLiteral("monospace"), 9));
  // The level colours are chosen for a dark background, like the map's.
  text_->setStyleSheet(QStringLiteral("QPlainTextEdit { background: #14171d; }"));
  layout->addWidget(text_, 1);

  connect(level_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { redraw(); });
  connect(clear, &QPushButton::clicked, this, [this] {
    records_.clear();
    redraw();
  });

  sink_ = std::make_shared<Sink>();
  sink_->panel = this;
  sink_->relay = relay_;
  logger_.addSink(sink_);
}

LogPanel::~LogPanel() {
  logger_.removeSink(sink_);
  relay_->detach();
}

QString LogPanel::visibleText() const { return text_->toPlainText(); }

void LogPanel::append(const core::LogRecord& record) {
  records_.push_back(record);
  if (records_.size() > kMaxRecords) records_.pop_front();
  if (static_cast<int>(record.level) >= level_->currentData().toInt()) appendLine(record);
  if (record.level >= core::LogLevel::kWarning) {
    emit problemLogged(QString::fromStdString(record.component + ": " + record.message));
  }
}

void LogPanel::appendLine(const core::LogRecord& record) {
  const char* colour = "#c8ccd4";
  if (record.level == core::LogLevel::kDebug) colour = "#7d8590";
  if (record.level == core::LogLevel::kWarning) colour = "#e8b04a";
  if (record.level == core::LogLevel::kError) colour = "#f06b5a";
  const QString line = QString::fromStdString(core::formatLogRecord(record)).toHtmlEscaped();
  text_->appendHtml(QStringLiteral("<span style=\"color:%1; white-space:pre\">%2</span>")
                        .arg(QLatin1String(colour), line));
}

void LogPanel::redraw() {
  text_->clear();
  const int minimum = level_->currentData().toInt();
  for (const auto& record : records_) {
    if (static_cast<int>(record.level) >= minimum) appendLine(record);
  }
}

}  // namespace tankside::gui
