#include "comparison_panel.h"

#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include "tankside/core/params/bundled_presets.h"
#include "tankside/core/params/preset_file.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::gui {

namespace {

constexpr int kPollMs = 100;
const char* const kFilters[] = {"ekf", "fastslam", "deadreckon"};

QString cellText(std::optional<double> value) {
  if (!value || !std::isfinite(*value)) return QStringLiteral("-");
  return QString::number(*value, 'g', 4);
}

}  // namespace

ComparisonPanel::ComparisonPanel(const core::ParameterRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout();
  const std::vector<std::string> presets = core::bundledPresetNames(core::bundledPresetDirectories());
  for (int set = 0; set < 2; ++set) {
    SetControls& c = sets_[static_cast<std::size_t>(set)];
    auto* row = new QHBoxLayout();
    c.parameters = new QComboBox(this);
    c.parameters->setObjectName(set == 0 ? "compare_a_parameters" : "compare_b_parameters");
    c.parameters->addItem(tr(kInForce), QString::fromLatin1(kInForce));
    for (const std::string& name : presets) {
      c.parameters->addItem(tr("preset %1").arg(QString::fromStdString(name)), QString::fromStdString(name));
    }
    c.parameters->addItem(tr(kChooseFile), QString::fromLatin1(kChooseFile));
    c.parameters->setToolTip(tr("The parameter set of this run: the values in force now (the Parameters dock), "
                                "or a preset over the defaults"));
    c.filter = new QComboBox(this);
    c.filter->setObjectName(set == 0 ? "compare_a_filter" : "compare_b_filter");
    c.filter->addItem(tr(kFilterAsSet), QString::fromLatin1(kFilterAsSet));
    for (const char* f : kFilters) c.filter->addItem(QString::fromLatin1(f), QString::fromLatin1(f));
    c.progress = new QProgressBar(this);
    c.progress->setRange(0, 1000);
    c.progress->setValue(0);
    c.progress->setTextVisible(true);
    c.progress->setFormat(QStringLiteral("%p%"));
    c.progress->setMaximumWidth(90);
    // The dock shares the Parameters' place: it must not widen it.
    for (QComboBox* box : {c.parameters, c.filter}) {
      box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
      box->setMinimumContentsLength(6);
    }
    row->addWidget(c.parameters, 3);
    row->addWidget(c.filter, 2);
    row->addWidget(c.progress, 1);
    form->addRow(set == 0 ? tr("A") : tr("B"), row);
    connect(c.parameters, qOverload<int>(&QComboBox::activated), this, [this, set](int index) {
      if (sets_[static_cast<std::size_t>(set)].parameters->itemData(index).toString() == QLatin1String(kChooseFile)) {
        chooseFile(set);
      }
    });
  }
  // B starts as the other filter on the same parameters: EKF against FastSLAM.
  const std::string filter_now = registry_.text("slam.filter");
  sets_[1].filter->setCurrentIndex(sets_[1].filter->findData(filter_now == "ekf" ? "fastslam" : "ekf"));
  layout->addLayout(form);

  auto* buttons = new QHBoxLayout();
  run_ = new QPushButton(tr("Run A and B"), this);
  run_->setObjectName("compare_run");
  run_->setToolTip(tr("Runs the open log twice in the background, once with each set, from its first true pose"));
  cancel_ = new QPushButton(tr("Cancel"), this);
  clear_ = new QPushButton(tr("Clear"), this);
  show_ = new QCheckBox(tr("Show"), this);
  show_->setToolTip(tr("Show both runs on the map and the plots"));
  show_->setChecked(true);
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addWidget(clear_);
  buttons->addWidget(show_);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  connect(run_, &QPushButton::clicked, this, [this] { run(); });
  connect(cancel_, &QPushButton::clicked, this, &ComparisonPanel::cancel);
  connect(clear_, &QPushButton::clicked, this, &ComparisonPanel::clear);
  connect(show_, &QCheckBox::toggled, this, [this] { emit resultsChanged(); });

  status_ = new QLabel(this);
  status_->setObjectName("compare_status");
  status_->setWordWrap(true);
  layout->addWidget(status_);

  table_ = new QTableWidget(static_cast<int>(core::comparisonMetrics().size()), 3, this);
  table_->setObjectName("compare_table");
  table_->setHorizontalHeaderLabels({tr("A"), tr("B"), tr("B - A")});
  QStringList rows;
  for (const core::ComparisonMetric& m : core::comparisonMetrics()) rows << QString::fromLatin1(m.label);
  table_->setVerticalHeaderLabels(rows);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setWordWrap(false);
  table_->verticalHeader()->setMinimumSectionSize(18);
  table_->verticalHeader()->setDefaultSectionSize(20);
  // A, B and B - A share the width, so the difference is in view at the dock's default width;
  // below 60 px a column the table scrolls sideways rather than eliding numbers.
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->horizontalHeader()->setMinimumSectionSize(60);
  table_->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  // Most of the dock's height goes to the metrics.
  table_->setMinimumHeight(table_->verticalHeader()->defaultSectionSize() * 5);
  layout->addWidget(table_, 1);

  differences_ = new QLabel(this);
  differences_->setObjectName("compare_differences");
  differences_->setWordWrap(true);
  differences_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(differences_);

  poll_ = new QTimer(this);
  poll_->setInterval(kPollMs);
  connect(poll_, &QTimer::timeout, this, &ComparisonPanel::poll);
  setLog({});
}

ComparisonPanel::~ComparisonPanel() = default;

void ComparisonPanel::setLog(const QString& path) {
  for (auto& r : runs_) r.reset();  // cancels and joins
  poll_->stop();
  log_ = path;
  const bool had = !results_.empty();
  results_.clear();
  fillTable();
  for (SetControls& c : sets_) c.progress->setValue(0);
  setStatus(log_.isEmpty() ? tr("Open a mission log to compare two parameter sets or filters on it.")
                           : tr("Choose A and B, then Run: both run over %1 in the background.")
                                 .arg(QFileInfo(log_).fileName()));
  updateEnabled();
  if (had) emit resultsChanged();
}

void ComparisonPanel::choose(int set, const QString& parameters, const QString& filter) {
  SetControls& c = sets_.at(static_cast<std::size_t>(set));
  int index = c.parameters->findData(parameters);
  if (index < 0) {
    // A file: listed before "preset file..." so it can be chosen again.
    index = c.parameters->count() - 1;
    c.parameters->insertItem(index, QFileInfo(parameters).fileName(), parameters);
    c.parameters->setItemData(index, parameters, Qt::ToolTipRole);
  }
  c.parameters->setCurrentIndex(index);
  const int f = c.filter->findData(filter);
  if (f >= 0) c.filter->setCurrentIndex(f);
}

void ComparisonPanel::chooseFile(int set) {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Preset for %1").arg(set == 0 ? "A" : "B"), {}, tr("Presets (*.yaml *.yml)"));
  if (path.isEmpty()) {
    sets_.at(static_cast<std::size_t>(set)).parameters->setCurrentIndex(0);
    return;
  }
  choose(set, path, sets_.at(static_cast<std::size_t>(set)).filter->currentData().toString());
}

std::map<std::string, core::ParameterValue> ComparisonPanel::valuesOf(int set, QString& why) const {
  const SetControls& c = sets_.at(static_cast<std::size_t>(set));
  const QString parameters = c.parameters->currentData().toString();
  const QString filter = c.filter->currentData().toString();
  const char* name = set == 0 ? "A" : "B";
  try {
    std::map<std::string, core::ParameterValue> values;
    if (parameters == QLatin1String(kInForce)) {
      // The pipeline's parameters only: the station's own (display.*) mean nothing to a run.
      core::ParameterRegistry known;
      core::defineCoreParameters(known);
      for (const auto& [key, value] : registry_.values()) {
        if (known.contains(key)) values.emplace(key, value);
      }
    } else {
      core::ParameterRegistry preset;
      core::defineCoreParameters(preset);
      core::loadPresetFile(preset,
                           core::resolvePreset(parameters.toStdString(), core::bundledPresetDirectories()));
      values = preset.values();
    }
    if (filter != QLatin1String(kFilterAsSet)) values["slam.filter"] = core::ParameterValue(filter.toStdString());
    return values;
  } catch (const std::exception& e) {
    why = tr("%1 cannot run: %2").arg(QLatin1String(name), QString::fromStdString(e.what()));
    return {};
  }
}

QString ComparisonPanel::describeSet(int set) const {
  const SetControls& c = sets_.at(static_cast<std::size_t>(set));
  return c.parameters->currentText();
}

bool ComparisonPanel::run() {
  if (log_.isEmpty()) {
    setStatus(tr("No mission log is open: open one (File > Open) to compare on it."));
    return false;
  }
  std::array<std::map<std::string, core::ParameterValue>, 2> values;
  for (int set = 0; set < 2; ++set) {
    QString why;
    values[static_cast<std::size_t>(set)] = valuesOf(set, why);
    if (!why.isEmpty()) {
      setStatus(why);
      return false;
    }
  }
  for (auto& r : runs_) r.reset();
  const bool had = !results_.empty();
  results_.clear();
  fillTable();
  for (int set = 0; set < 2; ++set) {
    const std::size_t i = static_cast<std::size_t>(set);
    set_titles_[i] = describeSet(set);
    core::ComparisonRequest request{log_.toStdString(), set == 0 ? "A" : "B", values[i], false};
    runs_[i] = std::make_unique<core::LogComparisonRun>(std::move(request));
    sets_[i].progress->setValue(0);
  }
  setStatus(tr("Running A and B over %1...").arg(QFileInfo(log_).fileName()));
  poll_->start();
  updateEnabled();
  if (had) emit resultsChanged();
  return true;
}

void ComparisonPanel::cancel() {
  if (!running()) return;
  for (auto& r : runs_) {
    if (r) r->cancel();
  }
  for (auto& r : runs_) r.reset();
  poll_->stop();
  setStatus(tr("Cancelled: nothing was kept of the runs."));
  updateEnabled();
}

bool ComparisonPanel::running() const { return runs_[0] != nullptr || runs_[1] != nullptr; }

void ComparisonPanel::clear() {
  cancel();
  const bool had = !results_.empty();
  results_.clear();
  fillTable();
  for (SetControls& c : sets_) c.progress->setValue(0);
  setStatus(log_.isEmpty() ? tr("Open a mission log to compare two parameter sets or filters on it.") : QString());
  updateEnabled();
  if (had) emit resultsChanged();
}

void ComparisonPanel::poll() {
  bool all_done = true;
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    if (!runs_[i]) continue;
    sets_[i].progress->setValue(static_cast<int>(std::lround(runs_[i]->progress() * 1000.0)));
    all_done = all_done && runs_[i]->finished();
  }
  if (all_done) finish();
}

void ComparisonPanel::finish() {
  poll_->stop();
  QStringList errors;
  std::vector<core::ComparisonResult> results;
  for (auto& r : runs_) {
    if (!r) continue;
    if (auto result = r->result()) {
      results.push_back(std::move(*result));
    } else {
      errors << QString::fromStdString(r->error());
    }
  }
  for (auto& r : runs_) r.reset();
  if (!errors.isEmpty() || results.size() != 2) {
    setStatus(tr("The comparison failed: %1").arg(errors.join("; ")));
    updateEnabled();
    return;
  }
  results_ = std::move(results);
  for (SetControls& c : sets_) c.progress->setValue(1000);
  fillTable();
  QStringList notes;
  for (const core::ComparisonResult& r : results_) {
    for (const std::string& n : r.notes) notes << QStringLiteral("%1: %2").arg(QString::fromStdString(r.label), QString::fromStdString(n));
  }
  setStatus(notes.isEmpty() ? tr("Done, both from the log's first true pose.") : notes.join("\n"));
  status_->setToolTip(tr("As `tankside-cli compare --init-from-truth` runs them: the same figures"));
  updateEnabled();
  emit resultsChanged();
}

void ComparisonPanel::fillTable() {
  const auto& metrics = core::comparisonMetrics();
  if (results_.size() == 2) {
    table_->setHorizontalHeaderLabels({tr("A: %1").arg(QString::fromStdString(results_[0].filter)),
                                       tr("B: %1").arg(QString::fromStdString(results_[1].filter)), tr("B - A")});
    for (int set = 0; set < 2; ++set) {
      table_->horizontalHeaderItem(set)->setToolTip(set_titles_[static_cast<std::size_t>(set)]);
    }
  } else {
    table_->setHorizontalHeaderLabels({tr("A"), tr("B"), tr("B - A")});
  }
  for (std::size_t row = 0; row < metrics.size(); ++row) {
    for (int column = 0; column < 3; ++column) {
      QString text;
      if (results_.size() == 2) {
        const std::optional<double> a = core::comparisonValue(results_[0], metrics[row].key);
        const std::optional<double> b = core::comparisonValue(results_[1], metrics[row].key);
        if (column == 0) text = cellText(a);
        if (column == 1) text = cellText(b);
        if (column == 2) text = a && b ? cellText(*b - *a) : QStringLiteral("-");
      }
      auto* item = new QTableWidgetItem(text);
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(static_cast<int>(row), column, item);
    }
  }
  // What differs between the two sets: the point of an A/B.
  if (results_.size() != 2) {
    differences_->clear();
    return;
  }
  std::map<std::string, std::pair<QString, QString>> differ;
  std::map<std::string, QString> a_values;
  std::map<std::string, QString> b_values;
  for (const auto& [name, value] : results_[0].changed) a_values[name] = QString::fromStdString(value);
  for (const auto& [name, value] : results_[1].changed) b_values[name] = QString::fromStdString(value);
  QStringList lines;
  const auto defaultText = [](const std::string&) { return QStringLiteral("default"); };
  for (const auto& [name, a] : a_values) {
    const auto b = b_values.find(name);
    if (b == b_values.end()) {
      lines << QStringLiteral("%1: A %2, B %3").arg(QString::fromStdString(name), a, defaultText(name));
    } else if (b->second != a) {
      lines << QStringLiteral("%1: A %2, B %3").arg(QString::fromStdString(name), a, b->second);
    }
  }
  for (const auto& [name, b] : b_values) {
    if (!a_values.contains(name)) {
      lines << QStringLiteral("%1: A %2, B %3").arg(QString::fromStdString(name), defaultText(name), b);
    }
  }
  differences_->setText(lines.isEmpty() ? tr("A and B use the same parameters.")
                                        : tr("A and B differ in: %1").arg(lines.join("; ")));
}

QString ComparisonPanel::statusText() const { return status_->text(); }
QString ComparisonPanel::differencesText() const { return differences_->text(); }
bool ComparisonPanel::overlaysShown() const { return show_->isChecked(); }

void ComparisonPanel::setStatus(const QString& text) { status_->setText(text); }

void ComparisonPanel::updateEnabled() {
  const bool busy = running();
  run_->setEnabled(!busy && !log_.isEmpty());
  cancel_->setEnabled(busy);
  clear_->setEnabled(!busy && !results_.empty());
  for (SetControls& c : sets_) {
    c.parameters->setEnabled(!busy);
    c.filter->setEnabled(!busy);
  }
}

std::vector<core::FilterTrack> ComparisonPanel::overlayTracks() const {
  std::vector<core::FilterTrack> tracks;
  if (!show_->isChecked()) return tracks;
  for (const core::ComparisonResult& r : results_) tracks.push_back(r.track);
  return tracks;
}

}  // namespace tankside::gui
