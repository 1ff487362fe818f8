#pragma once
// The parameter panel: generated from the registry's specs, grouped by the first word of
// each dotted name. Every edit goes through the registry, which validates it: an accepted
// value applies at once (the pipeline picks it up at its next frame), a refused one is shown
// in red with the reason and leaves the registry unchanged.

#include <map>
#include <memory>
#include <string>

#include <QWidget>

#include "tankside/core/params/parameter_registry.h"

class QLineEdit;
class QTreeWidget;
class QTreeWidgetItem;

namespace tankside::gui {

class GuiThreadRelay;

class ParameterPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ParameterPanel(core::ParameterRegistry& registry, QWidget* parent = nullptr);
  ~ParameterPanel() override;

  // The editor of a parameter (a QLineEdit, QCheckBox or QComboBox), or nullptr.
  QWidget* editorFor(const std::string& name) const;

  // Shows only the parameters whose name contains `text`.
  void setFilter(const QString& text);

 signals:
  void parameterApplied(const QString& name, const QString& value);
  void parameterRefused(const QString& reason);

 private:
  void build();
  void addEditor(const core::ParameterSpec& spec, QTreeWidgetItem* item);
  void commitText(const std::string& name, QLineEdit* editor);
  void commitValue(const std::string& name, const core::ParameterValue& value);
  void showValue(const std::string& name);
  void loadPreset();
  void savePreset();

  core::ParameterRegistry& registry_;
  QTreeWidget* tree_ = nullptr;
  QLineEdit* filter_ = nullptr;
  std::map<std::string, QWidget*> editors_;
  std::shared_ptr<GuiThreadRelay> relay_;
  int listener_ = 0;
};

}  // namespace tankside::gui
