#pragma once
// The parameter panel: generated from the registry's specs, grouped by the first word of
// each dotted name. Every edit goes through the registry, which validates it: an accepted
// value applies at once (the pipeline picks it up at its next frame), a refused one is shown
// where it was made: the field turns red and the reason appears on a row beside it (and, by
// the signals, in the log). The pipeline's own refusals (a combination its options refuse)
// are shown the same way on the fields they name, while other modules' edits go on working.
//
// A search line filters by name and description; values that differ from their defaults are
// shown in bold blue; the context menu resets one value or a whole group (Reset group sets
// them all in one change); presets are loaded and saved as YAML files.

#include <map>
#include <memory>
#include <set>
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
  // The tree row of a parameter, or of a group (its first word), or nullptr.
  QTreeWidgetItem* itemFor(const std::string& name) const;
  QTreeWidgetItem* groupItemFor(const std::string& group) const;

  // Shows only the parameters whose name or description contains `text`.
  void setFilter(const QString& text);

  // The reason shown beside a parameter's field (empty when it is not refused), whole; and
  // the row that shows it, broken into lines that fit the panel's width (null when none).
  QString refusalShown(const std::string& name) const;
  QTreeWidgetItem* refusalRowFor(const std::string& name) const;
  // The width a reason row's lines must fit in (pixels), for the panel's width now.
  int reasonWidthPx() const;
  // Whether the row shows the value as differing from its default.
  bool highlightedAsChanged(const std::string& name) const;

  // Back to the default: one value, or every value of a group ("laser", "fastslam").
  void resetParameter(const std::string& name);
  void resetGroup(const std::string& group);

  // Presets (the buttons ask for a path and call these). Return the error, or empty.
  QString loadPresetFrom(const QString& path);
  QString savePresetTo(const QString& path);

 public slots:
  // The pipeline's refusals (StationState::refused_parameters): these fields are shown
  // refused with their reasons; fields it refused before and not now are cleared.
  void showPipelineRefusals(const std::map<std::string, std::string>& by_parameter);

 signals:
  void parameterApplied(const QString& name, const QString& value);
  void parameterRefused(const QString& reason);

 private:
  void build();
  void addEditor(const core::ParameterSpec& spec, QTreeWidgetItem* item);
  void commitText(const std::string& name, QLineEdit* editor);
  void commitValue(const std::string& name, const core::ParameterValue& value);
  void showValue(const std::string& name);
  void showRefusal(const std::string& name, const std::string& reason);
  void clearRefusal(const std::string& name);
  // Shows the refusal that applies now (the edit's, else the pipeline's) or none.
  void settleRefusal(const std::string& name);
  // Breaks every reason row's text again for the tree's width now.
  void wrapReasons();
  bool eventFilter(QObject* watched, QEvent* event) override;
  void showContextMenu(const QPoint& at);
  void loadPreset();
  void savePreset();

  core::ParameterRegistry& registry_;
  QTreeWidget* tree_ = nullptr;
  QLineEdit* filter_ = nullptr;
  std::map<std::string, QWidget*> editors_;
  std::map<std::string, QTreeWidgetItem*> items_;
  std::map<std::string, QTreeWidgetItem*> groups_;
  std::map<std::string, QTreeWidgetItem*> reason_rows_;  // refused parameters only
  std::map<std::string, std::string> edit_refusals_;      // refused by the registry at the field
  std::map<std::string, std::string> pipeline_refusals_;  // refused by the pipeline
  std::shared_ptr<GuiThreadRelay> relay_;
  int listener_ = 0;
};

}  // namespace tankside::gui
