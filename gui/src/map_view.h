#pragma once
// The map: a top-down VTK view of the world frame (x right, y up, metres) with a metric grid,
// the world axes at the origin and a scale legend. VTK stays behind a pimpl so that no VTK
// header reaches the rest of the station.

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QImage>
#include <QWidget>

#include "station_parameters.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/model/snapshot.h"

namespace tankside::gui {

class MapView : public QWidget {
  Q_OBJECT

 public:
  explicit MapView(QWidget* parent = nullptr);
  ~MapView() override;

  // Rebuilds the grid and legend; takes effect at the next render.
  void setDisplayOptions(const MapDisplayOptions& options);
  const MapDisplayOptions& displayOptions() const;

  // The tank: closed outer wall and pillar polygons, world frame, metres.
  void setTank(const std::vector<std::vector<Eigen::Vector2d>>& polygons_m);
  // The true vehicle marker (a triangle pointing along +x of the body) and its track up to
  // the time shown (the station takes it from its history: the view keeps none).
  void setVehiclePose(const core::Pose2& world_from_body);
  void setTrack(const std::vector<Eigen::Vector2d>& points_m);
  std::size_t trackLength() const;

  // The pipeline's estimate: the estimated vehicle, the pose's 2-sigma ellipse, each landmark
  // with its 2-sigma ellipse (permanent ones bright, tentative ones dim), for FastSLAM the
  // particle cloud; and the estimated track up to the time shown, given apart.
  void setEstimate(const core::Snapshot& snapshot);
  void setEstimatedTrack(const std::vector<Eigen::Vector2d>& points_m);
  void clearEstimate();
  std::size_t estimateTrackLength() const;
  // The estimated pose drawn now, if any.
  std::optional<core::Pose2> drawnEstimate() const;
  std::size_t drawnLandmarks() const;
  std::size_t drawnParticles() const;

  // Frames the tank when one is set, else the whole grid.
  void fitView();

  // Renders now and returns what the view shows, as the user sees it.
  QImage grabRendered();

 private:
  class Internals;
  std::unique_ptr<Internals> internals_;
};

}  // namespace tankside::gui
