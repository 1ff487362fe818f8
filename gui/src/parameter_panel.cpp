#include "parameter_panel.h"

#include <algorithm>

#include <QCheckBox>
#include <QComboBox>
#include <QEvent>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "gui_thread_relay.h"
#include "text_layout.h"
#include "tankside/core/params/preset_file.h"

namespace tankside::gui {

namespace {

constexpr int kNameColumn = 0;
constexpr int kValueColumn = 1;
constexpr int kUnitColumn = 2;
constexpr const char* kRefusedStyle =
    "QLineEdit, QComboBox, QCheckBox { background: #7a2020; color: white; }";
constexpr const char* kChangedStyle = "QLineEdit, QComboBox { font-weight: bold; color: #3c8cff; }";
const QColor kChangedColour(60, 140, 255);
const QColor kReasonColour(255, 110, 100);

QString toolTipFor(const core::ParameterSpec& spec) {
  QString tip = QString::fromStdString(spec.name + "\n" + spec.description + "\ndefault: " +
                                       core::formatParameterValue(spec.default_value));
  if (spec.minimum || spec.maximum) tip += QString::fromStdString("\nrange: " + spec.rangeText());
  if (!spec.unit.empty()) tip += QString::fromStdString(" " + spec.unit);
  return tip;
}

}  // namespace

ParameterPanel::ParameterPanel(core::ParameterRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry), relay_(std::make_shared<GuiThreadRelay>(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  filter_ = new QLineEdit(this);
  filter_->setPlaceholderText(tr("Search parameters (name or description)"));
  filter_->setClearButtonEnabled(true);
  filter_->setObjectName("parameter_filter");
  layout->addWidget(filter_);
  connect(filter_, &QLineEdit::textChanged, this, &ParameterPanel::setFilter);

  tree_ = new QTreeWidget(this);
  tree_->setColumnCount(3);
  tree_->setHeaderLabels({tr("Parameter"), tr("Value"), tr("Unit")});
  // Long names (sim.forward.laser...) must not push the values out of sight: the name column
  // has a fixed, adjustable width and the full name is in its tooltip.
  tree_->header()->setSectionResizeMode(kNameColumn, QHeaderView::Interactive);
  tree_->setColumnWidth(kNameColumn, 190);
  tree_->header()->setSectionResizeMode(kValueColumn, QHeaderView::Stretch);
  tree_->header()->setSectionResizeMode(kUnitColumn, QHeaderView::ResizeToContents);
  tree_->setAlternatingRowColors(true);
  tree_->setWordWrap(true);
  // A refusal's reason is broken into lines for the width the tree has, again when it changes.
  tree_->viewport()->installEventFilter(this);
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(tree_, &QTreeWidget::customContextMenuRequested, this, &ParameterPanel::showContextMenu);
  layout->addWidget(tree_, 1);

  auto* buttons = new QHBoxLayout();
  auto* load = new QPushButton(tr("Load preset…"), this);
  auto* save = new QPushButton(tr("Save preset…"), this);
  auto* defaults = new QPushButton(tr("All defaults"), this);
  defaults->setToolTip(tr("Set every parameter back to its default (right-click a row or a group for one "
                          "value or one group)"));
  buttons->addWidget(load);
  buttons->addWidget(save);
  buttons->addStretch(1);
  buttons->addWidget(defaults);
  layout->addLayout(buttons);
  connect(load, &QPushButton::clicked, this, &ParameterPanel::loadPreset);
  connect(save, &QPushButton::clicked, this, &ParameterPanel::savePreset);
  connect(defaults, &QPushButton::clicked, this, [this] { registry_.resetToDefaults(); });

  build();

  // Values can change elsewhere (a loaded preset, the command line, a replayed log): follow
  // them on the GUI thread. A changed value ends the refusal of what was typed before.
  std::weak_ptr<GuiThreadRelay> relay = relay_;
  listener_ = registry_.addListener([this, relay](const std::string& name,
                                                  const core::ParameterValue&) {
    if (auto r = relay.lock()) {
      r->post([this, name] {
        if (edit_refusals_.erase(name) > 0) settleRefusal(name);
        showValue(name);
      });
    }
  });
}

ParameterPanel::~ParameterPanel() {
  registry_.removeListener(listener_);
  relay_->detach();
}

void ParameterPanel::build() {
  for (const core::ParameterSpec& spec : registry_.specs()) {
    const auto dot = spec.name.find('.');
    const std::string group = dot == std::string::npos ? "general" : spec.name.substr(0, dot);
    QTreeWidgetItem*& group_item = groups_[group];
    if (group_item == nullptr) {
      group_item = new QTreeWidgetItem(tree_, {QString::fromStdString(group)});
      group_item->setFirstColumnSpanned(true);
      QFont bold = group_item->font(kNameColumn);
      bold.setBold(true);
      group_item->setFont(kNameColumn, bold);
      group_item->setData(kNameColumn, Qt::UserRole + 1, QString::fromStdString(group));
    }
    auto* item = new QTreeWidgetItem(group_item);
    item->setText(kNameColumn,
                  QString::fromStdString(dot == std::string::npos ? spec.name : spec.name.substr(dot + 1)));
    item->setText(kUnitColumn, QString::fromStdString(spec.unit));
    item->setToolTip(kNameColumn, toolTipFor(spec));
    item->setData(kNameColumn, Qt::UserRole, QString::fromStdString(spec.name));
    item->setData(kNameColumn, Qt::UserRole + 2, QString::fromStdString(spec.description));
    items_[spec.name] = item;
    addEditor(spec, item);
  }
  tree_->expandAll();
}

void ParameterPanel::addEditor(const core::ParameterSpec& spec, QTreeWidgetItem* item) {
  const std::string name = spec.name;
  QWidget* editor = nullptr;
  switch (spec.type) {
    case core::ParameterType::kFlag: {
      auto* box = new QCheckBox(tree_);
      connect(box, &QCheckBox::toggled, this, [this, name](bool on) { commitValue(name, on); });
      editor = box;
      break;
    }
    case core::ParameterType::kChoice: {
      auto* combo = new QComboBox(tree_);
      for (const auto& c : spec.choices) combo->addItem(QString::fromStdString(c));
      connect(combo, &QComboBox::textActivated, this, [this, name](const QString& text) {
        commitValue(name, text.toStdString());
      });
      editor = combo;
      break;
    }
    default: {
      auto* line = new QLineEdit(tree_);
      connect(line, &QLineEdit::editingFinished, this,
              [this, name, line] { commitText(name, line); });
      editor = line;
      break;
    }
  }
  editor->setObjectName(QString::fromStdString(name));
  editor->setToolTip(toolTipFor(spec));
  tree_->setItemWidget(item, kValueColumn, editor);
  editors_[name] = editor;
  showValue(name);
}

QWidget* ParameterPanel::editorFor(const std::string& name) const {
  const auto it = editors_.find(name);
  return it == editors_.end() ? nullptr : it->second;
}

QTreeWidgetItem* ParameterPanel::itemFor(const std::string& name) const {
  const auto it = items_.find(name);
  return it == items_.end() ? nullptr : it->second;
}

QTreeWidgetItem* ParameterPanel::groupItemFor(const std::string& group) const {
  const auto it = groups_.find(group);
  return it == groups_.end() ? nullptr : it->second;
}

void ParameterPanel::setFilter(const QString& text) {
  if (filter_->text() != text) {
    const QSignalBlocker block(filter_);
    filter_->setText(text);
  }
  for (int g = 0; g < tree_->topLevelItemCount(); ++g) {
    QTreeWidgetItem* group = tree_->topLevelItem(g);
    bool any = false;
    for (int i = 0; i < group->childCount(); ++i) {
      QTreeWidgetItem* item = group->child(i);
      const bool match = item->data(kNameColumn, Qt::UserRole).toString().contains(text, Qt::CaseInsensitive) ||
                         item->data(kNameColumn, Qt::UserRole + 2).toString().contains(text, Qt::CaseInsensitive);
      item->setHidden(!match);
      any = any || match;
    }
    group->setHidden(!any);
  }
}

QString ParameterPanel::refusalShown(const std::string& name) const {
  const auto it = reason_rows_.find(name);
  return it == reason_rows_.end() ? QString() : it->second->toolTip(kNameColumn);
}

QTreeWidgetItem* ParameterPanel::refusalRowFor(const std::string& name) const {
  const auto it = reason_rows_.find(name);
  return it == reason_rows_.end() ? nullptr : it->second;
}

int ParameterPanel::reasonWidthPx() const {
  // A reason row sits two levels below a group: its text starts three indentations in (the
  // root's decoration is one), and the item keeps a few pixels of margin each side.
  return std::max(60, tree_->viewport()->width() - 3 * tree_->indentation() - 12);
}

void ParameterPanel::wrapReasons() {
  const QFontMetricsF metrics(tree_->font());
  for (const auto& [name, row] : reason_rows_) {
    const QString text = row->toolTip(kNameColumn);
    const QString wrapped = wrapText(text, metrics, reasonWidthPx()).join(QLatin1Char('\n'));
    if (row->text(kNameColumn) != wrapped) row->setText(kNameColumn, wrapped);
  }
}

bool ParameterPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == tree_->viewport() && event->type() == QEvent::Resize) wrapReasons();
  return QWidget::eventFilter(watched, event);
}

bool ParameterPanel::highlightedAsChanged(const std::string& name) const {
  const QTreeWidgetItem* item = itemFor(name);
  return item != nullptr && item->font(kNameColumn).bold();
}

void ParameterPanel::commitText(const std::string& name, QLineEdit* editor) {
  try {
    registry_.setFromText(name, editor->text().toStdString());
    if (edit_refusals_.erase(name) > 0) settleRefusal(name);
    showValue(name);  // canonical formatting
    emit parameterApplied(QString::fromStdString(name), editor->text());
  } catch (const core::ParameterError& e) {
    edit_refusals_[name] = e.what();
    showRefusal(name, e.what());
    emit parameterRefused(QString::fromUtf8(e.what()));
  }
}

void ParameterPanel::commitValue(const std::string& name, const core::ParameterValue& value) {
  try {
    registry_.set(name, value);
    if (edit_refusals_.erase(name) > 0) settleRefusal(name);
    showValue(name);
    emit parameterApplied(QString::fromStdString(name),
                          QString::fromStdString(core::formatParameterValue(value)));
  } catch (const core::ParameterError& e) {
    edit_refusals_[name] = e.what();
    showRefusal(name, e.what());
    emit parameterRefused(QString::fromUtf8(e.what()));
    showValue(name);
  }
}

void ParameterPanel::showValue(const std::string& name) {
  QWidget* editor = editorFor(name);
  QTreeWidgetItem* item = itemFor(name);
  if (editor == nullptr || item == nullptr) return;
  const core::ParameterSpec spec = registry_.spec(name);
  const core::ParameterValue value = registry_.value(name);
  const bool changed = !(value == spec.default_value);
  const bool refused = reason_rows_.count(name) > 0;
  {
    const QSignalBlocker block(editor);
    if (auto* box = qobject_cast<QCheckBox*>(editor)) {
      box->setChecked(std::get<bool>(value));
    } else if (auto* combo = qobject_cast<QComboBox*>(editor)) {
      combo->setCurrentText(QString::fromStdString(std::get<std::string>(value)));
    } else if (auto* line = qobject_cast<QLineEdit*>(editor)) {
      // What is being typed, or a refused text, stays for the operator to correct.
      const bool keep_typed = (line->hasFocus() && line->isModified()) || edit_refusals_.count(name) > 0;
      if (!keep_typed) {
        line->setText(QString::fromStdString(core::formatParameterValue(value)));
        line->setModified(false);
      }
    }
  }
  editor->setStyleSheet(refused ? kRefusedStyle : changed ? kChangedStyle : "");
  QFont font = item->font(kNameColumn);
  font.setBold(changed);
  item->setFont(kNameColumn, font);
  item->setForeground(kNameColumn, changed ? QBrush(kChangedColour) : QBrush());
  QString tip = toolTipFor(spec);
  if (changed) tip += tr("\nchanged from the default");
  item->setToolTip(kNameColumn, tip);
  if (!refused) editor->setToolTip(tip);
}

void ParameterPanel::showRefusal(const std::string& name, const std::string& reason) {
  QTreeWidgetItem* item = itemFor(name);
  QWidget* editor = editorFor(name);
  if (item == nullptr || editor == nullptr) return;
  QTreeWidgetItem*& row = reason_rows_[name];
  if (row == nullptr) {
    row = new QTreeWidgetItem(item);
    row->setFirstColumnSpanned(true);
    row->setForeground(kNameColumn, QBrush(kReasonColour));
    row->setFlags(Qt::ItemIsEnabled);
    item->setExpanded(true);
  }
  const QString text = QString::fromStdString(reason);
  row->setToolTip(kNameColumn, text);
  wrapReasons();
  editor->setStyleSheet(kRefusedStyle);
  editor->setToolTip(text);
}

void ParameterPanel::clearRefusal(const std::string& name) {
  const auto it = reason_rows_.find(name);
  if (it != reason_rows_.end()) {
    delete it->second;
    reason_rows_.erase(it);
  }
  showValue(name);
}

void ParameterPanel::settleRefusal(const std::string& name) {
  if (const auto edit = edit_refusals_.find(name); edit != edit_refusals_.end()) {
    showRefusal(name, edit->second);
  } else if (const auto pipeline = pipeline_refusals_.find(name); pipeline != pipeline_refusals_.end()) {
    showRefusal(name, pipeline->second);
  } else {
    clearRefusal(name);
  }
}

void ParameterPanel::showPipelineRefusals(const std::map<std::string, std::string>& by_parameter) {
  for (auto it = pipeline_refusals_.begin(); it != pipeline_refusals_.end();) {
    const std::string name = it->first;
    if (by_parameter.count(name) > 0) {
      ++it;
      continue;
    }
    it = pipeline_refusals_.erase(it);
    settleRefusal(name);
  }
  for (const auto& [name, reason] : by_parameter) {
    if (itemFor(name) == nullptr) continue;
    pipeline_refusals_[name] = reason;
    if (edit_refusals_.count(name) == 0) showRefusal(name, reason);  // what was typed last speaks first
  }
}

void ParameterPanel::resetParameter(const std::string& name) {
  registry_.set(name, registry_.spec(name).default_value);
  if (edit_refusals_.erase(name) > 0) settleRefusal(name);
  showValue(name);
  emit parameterApplied(QString::fromStdString(name),
                        QString::fromStdString(core::formatParameterValue(registry_.value(name))));
}

void ParameterPanel::resetGroup(const std::string& group) {
  std::vector<std::pair<std::string, core::ParameterValue>> defaults;
  for (const core::ParameterSpec& spec : registry_.specs()) {
    if (spec.name.rfind(group + ".", 0) == 0) defaults.emplace_back(spec.name, spec.default_value);
  }
  if (defaults.empty()) return;
  registry_.setAll(defaults);  // one change: the pipeline sees the whole group reset at once
  for (const auto& [name, value] : defaults) {
    if (edit_refusals_.erase(name) > 0) settleRefusal(name);
    showValue(name);
  }
  emit parameterApplied(QString::fromStdString(group + ".*"), tr("defaults (%1 values)").arg(defaults.size()));
}

void ParameterPanel::showContextMenu(const QPoint& at) {
  QTreeWidgetItem* item = tree_->itemAt(at);
  if (item == nullptr) return;
  QMenu menu(this);
  const std::string name = item->data(kNameColumn, Qt::UserRole).toString().toStdString();
  std::string group = item->data(kNameColumn, Qt::UserRole + 1).toString().toStdString();
  if (!name.empty()) {
    const std::string fallback = core::formatParameterValue(registry_.spec(name).default_value);
    menu.addAction(tr("Reset %1 to %2").arg(QString::fromStdString(name), QString::fromStdString(fallback)),
                   this, [this, name] { resetParameter(name); });
    group = name.substr(0, name.find('.'));
  }
  if (!group.empty()) {
    menu.addAction(tr("Reset every %1.* value").arg(QString::fromStdString(group)), this,
                   [this, group] { resetGroup(group); });
  }
  if (!menu.isEmpty()) menu.exec(tree_->viewport()->mapToGlobal(at));
}

QString ParameterPanel::loadPresetFrom(const QString& path) {
  try {
    const std::size_t count = core::loadPresetFile(registry_, path.toStdString());
    emit parameterApplied(path, tr("%1 values").arg(count));
    return {};
  } catch (const core::PresetError& e) {
    emit parameterRefused(QString::fromUtf8(e.what()));
    return QString::fromUtf8(e.what());
  } catch (const core::ParameterError& e) {
    emit parameterRefused(QString::fromUtf8(e.what()));
    return QString::fromUtf8(e.what());
  }
}

QString ParameterPanel::savePresetTo(const QString& path) {
  try {
    core::savePresetFile(registry_, path.toStdString());
    emit parameterApplied(path, tr("saved"));
    return {};
  } catch (const core::PresetError& e) {
    emit parameterRefused(QString::fromUtf8(e.what()));
    return QString::fromUtf8(e.what());
  }
}

void ParameterPanel::loadPreset() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Load parameter preset"), {},
                                                    tr("Presets (*.yaml *.yml);;All files (*)"));
  if (!path.isEmpty()) loadPresetFrom(path);
}

void ParameterPanel::savePreset() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save parameter preset"),
                                                    QStringLiteral("preset.yaml"),
                                                    tr("Presets (*.yaml *.yml)"));
  if (!path.isEmpty()) savePresetTo(path);
}

}  // namespace tankside::gui
