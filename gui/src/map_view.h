#pragma once
// The map: a top-down VTK view of the world frame (x right, y up, metres) with a metric grid,
// the world axes at the origin and a scale legend. VTK stays behind a pimpl so that no VTK
// header reaches the rest of the station.

#include <memory>

#include <QImage>
#include <QWidget>

#include "station_parameters.h"

namespace tankside::gui {

class MapView : public QWidget {
  Q_OBJECT

 public:
  explicit MapView(QWidget* parent = nullptr);
  ~MapView() override;

  // Rebuilds the grid and legend; takes effect at the next render.
  void setDisplayOptions(const MapDisplayOptions& options);
  const MapDisplayOptions& displayOptions() const;

  // Frames the whole grid (or the given half-width around the origin) in the view.
  void fitView();

  // Renders now and returns what the view shows, as the user sees it.
  QImage grabRendered();

 private:
  class Internals;
  std::unique_ptr<Internals> internals_;
};

}  // namespace tankside::gui
