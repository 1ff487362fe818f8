#include "parameter_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLineEdit>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "gui_thread_relay.h"
#include "tankside/core/params/preset_file.h"

namespace tankside::gui {

namespace {

constexpr int kNameColumn = 0;
constexpr int kValueColumn = 1;
constexpr int kUnitColumn = 2;
constexpr const char* kRefusedStyle = "QLineEdit { background: #5a2020; color: white; }";

QString toolTipFor(const core::ParameterSpec& spec) {
  QString tip = QString::fromStdString(spec.name + "\n" + spec.description + "\ndefault: " +
                                       core::formatParameterValue(spec.default_value));
  if (spec.minimum || spec.maximum) {
    tip += QString::fromStdString(
        "\nrange: " + (spec.minimum ? core::formatParameterValue(*spec.minimum) : "") + " .. " +
        (spec.maximum ? core::formatParameterValue(*spec.maximum) : ""));
  }
  if (!spec.unit.empty()) tip += QString::fromStdString(" " + spec.unit);
  return tip;
}

}  // namespace

ParameterPanel::ParameterPanel(core::ParameterRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry), relay_(std::make_shared<GuiThreadRelay>(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  filter_ = new QLineEdit(this);
  filter_->setPlaceholderText(tr("Filter parameters"));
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
  layout->addWidget(tree_, 1);

  auto* buttons = new QHBoxLayout();
  auto* load = new QPushButton(tr("Load preset…"), this);
  auto* save = new QPushButton(tr("Save preset…"), this);
  auto* defaults = new QPushButton(tr("Defaults"), this);
  defaults->setToolTip(tr("Set every parameter back to its default"));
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
  // them on the GUI thread.
  std::weak_ptr<GuiThreadRelay> relay = relay_;
  listener_ = registry_.addListener([this, relay](const std::string& name,
                                                  const core::ParameterValue&) {
    if (auto r = relay.lock()) r->post([this, name] { showValue(name); });
  });
}

ParameterPanel::~ParameterPanel() {
  registry_.removeListener(listener_);
  relay_->detach();
}

void ParameterPanel::build() {
  std::map<std::string, QTreeWidgetItem*> groups;
  for (const core::ParameterSpec& spec : registry_.specs()) {
    const auto dot = spec.name.find('.');
    const std::string group = dot == std::string::npos ? "general" : spec.name.substr(0, dot);
    QTreeWidgetItem*& group_item = groups[group];
    if (group_item == nullptr) {
      group_item = new QTreeWidgetItem(tree_, {QString::fromStdString(group)});
      group_item->setFirstColumnSpanned(true);
      QFont bold = group_item->font(kNameColumn);
      bold.setBold(true);
      group_item->setFont(kNameColumn, bold);
    }
    auto* item = new QTreeWidgetItem(group_item);
    item->setText(kNameColumn,
                  QString::fromStdString(dot == std::string::npos ? spec.name : spec.name.substr(dot + 1)));
    item->setText(kUnitColumn, QString::fromStdString(spec.unit));
    item->setToolTip(kNameColumn, toolTipFor(spec));
    item->setData(kNameColumn, Qt::UserRole, QString::fromStdString(spec.name));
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

void ParameterPanel::setFilter(const QString& text) {
  for (int g = 0; g < tree_->topLevelItemCount(); ++g) {
    QTreeWidgetItem* group = tree_->topLevelItem(g);
    bool any = false;
    for (int i = 0; i < group->childCount(); ++i) {
      QTreeWidgetItem* item = group->child(i);
      const bool match = item->data(kNameColumn, Qt::UserRole).toString().contains(text, Qt::CaseInsensitive);
      item->setHidden(!match);
      any = any || match;
    }
    group->setHidden(!any);
  }
}

void ParameterPanel::commitText(const std::string& name, QLineEdit* editor) {
  try {
    registry_.setFromText(name, editor->text().toStdString());
    editor->setStyleSheet({});
    editor->setToolTip(toolTipFor(registry_.spec(name)));
    showValue(name);  // canonical formatting
    emit parameterApplied(QString::fromStdString(name), editor->text());
  } catch (const core::ParameterError& e) {
    editor->setStyleSheet(kRefusedStyle);
    editor->setToolTip(QString::fromUtf8(e.what()));
    emit parameterRefused(QString::fromUtf8(e.what()));
  }
}

void ParameterPanel::commitValue(const std::string& name, const core::ParameterValue& value) {
  try {
    registry_.set(name, value);
    emit parameterApplied(QString::fromStdString(name),
                          QString::fromStdString(core::formatParameterValue(value)));
  } catch (const core::ParameterError& e) {
    emit parameterRefused(QString::fromUtf8(e.what()));
    showValue(name);
  }
}

void ParameterPanel::showValue(const std::string& name) {
  QWidget* editor = editorFor(name);
  if (editor == nullptr) return;
  const core::ParameterValue value = registry_.value(name);
  const QSignalBlocker block(editor);
  if (auto* box = qobject_cast<QCheckBox*>(editor)) {
    box->setChecked(std::get<bool>(value));
  } else if (auto* combo = qobject_cast<QComboBox*>(editor)) {
    combo->setCurrentText(QString::fromStdString(std::get<std::string>(value)));
  } else if (auto* line = qobject_cast<QLineEdit*>(editor)) {
    if (!line->hasFocus() || !line->isModified()) {
      line->setText(QString::fromStdString(core::formatParameterValue(value)));
      line->setModified(false);
      line->setStyleSheet({});
    }
  }
}

void ParameterPanel::loadPreset() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Load parameter preset"), {},
                                                    tr("Presets (*.yaml *.yml);;All files (*)"));
  if (path.isEmpty()) return;
  try {
    const std::size_t count = core::loadPresetFile(registry_, path.toStdString());
    emit parameterApplied(path, tr("%1 values").arg(count));
  } catch (const core::PresetError& e) {
    emit parameterRefused(QString::fromUtf8(e.what()));
  } catch (const core::ParameterError& e) {
    emit parameterRefused(QString::fromUtf8(e.what()));
  }
}

void ParameterPanel::savePreset() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save parameter preset"),
                                                    QStringLiteral("preset.yaml"),
                                                    tr("Presets (*.yaml *.yml)"));
  if (path.isEmpty()) return;
  try {
    core::savePresetFile(registry_, path.toStdString());
  } catch (const core::PresetError& e) {
    emit parameterRefused(QString::fromUtf8(e.what()));
  }
}

}  // namespace tankside::gui
