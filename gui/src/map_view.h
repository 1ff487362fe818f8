#pragma once
// The map: a top-down VTK view of the world frame (x right, y up, metres) with a metric grid,
// the world axes at the origin and a scale legend. VTK stays behind a pimpl so that no VTK
// header reaches the rest of the station.

#include <memory>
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
  // The vehicle marker (a triangle pointing along +x of the body) and its track.
  void setVehiclePose(const core::Pose2& world_from_body);
  void appendTrack(const std::vector<Eigen::Vector2d>& points_m);
  void clearTrack();
  std::size_t trackLength() const;

  // The pipeline's estimate: the estimated vehicle and its track, the pose's 2-sigma ellipse,
  // each landmark with its 2-sigma ellipse (permanent ones bright, tentative ones dim) and,
  // for FastSLAM, the particle cloud.
  void setEstimate(const core::Snapshot& snapshot);
  void clearEstimate();
  std::size_t estimateTrackLength() const;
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
