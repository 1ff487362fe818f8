#pragma once
// The map: a top-down VTK view of the world frame (x right, y up, metres) with a metric grid,
// the world axes at the origin and a scale legend. VTK stays behind a pimpl so that no VTK
// header reaches the rest of the station.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <QColor>
#include <QImage>
#include <QWidget>

#include "station_parameters.h"
#include "tankside/core/model/pose2.h"
#include "tankside/core/model/snapshot.h"

namespace tankside::gui {

// A track drawn beside the estimate's (dead reckoning, ground truth), world frame, metres.
struct MapTrackLayer {
  std::string label;
  QColor colour;
  std::vector<Eigen::Vector2d> points_m;
};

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
  // The effective sample size of the particle weights drawn (1 / sum of squared normalised
  // weights), shown beside the cloud; 0 without particles. Particles are coloured by weight,
  // dim blue (least) to bright yellow (most).
  double drawnEffectiveSampleSize() const;
  // What the map says about the filter's check of its own consistency (Snapshot::consistency):
  // while it is overconfident, a warning across the top that the ellipses and the cloud
  // understate its error, and the pose ellipse drawn in the warning colour. Empty otherwise: a
  // pessimistic filter (its uncertainty larger than its errors) misleads no pilot into trusting
  // it, and the filters' corner noise model is pessimistic on most logs (the simulator's too).
  std::string drawnConsistencyNote() const;

  // Review layers, each replaced whole by the state given (nothing accumulates here):
  // reference tracks beside the estimate's, one polyline each in its colour.
  void setReferenceTracks(const std::vector<MapTrackLayer>& tracks);
  std::size_t drawnReferenceTracks() const;
  // The current step of `snapshot` placed at its estimated pose: the range scan's valid
  // readings (points), its lines and corners, and the step's association links: from each
  // pairing's observation (Snapshot::links) to its landmark, or, where the filter reports no
  // pairings, from each corner to the landmark it was associated with.
  void setCurrentStep(const core::Snapshot& snapshot);
  void clearCurrentStep();
  std::size_t drawnScanPoints() const;
  std::size_t drawnScanLines() const;
  std::size_t drawnCorners() const;
  std::size_t drawnAssociations() const;

  // What fitView() frames when no tank is set (a log without its tank's outline: the extent
  // of its tracks and landmarks); nullopt: the whole grid. World frame, metres.
  struct Extent {
    Eigen::Vector2d min_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d max_m = Eigen::Vector2d::Zero();
  };
  void setContentExtent(const std::optional<Extent>& extent);
  // Frames the tank when one is set, else the content extent, else the whole grid. Until the
  // user pans or zooms, the view frames it again whenever its size changes.
  void fitView();
  bool keepsFitting() const;
  // The part of the world the view shows now (its camera's frame).
  Extent framedExtent() const;

  // Renders now and returns what the view shows, as the user sees it.
  QImage grabRendered();
  // Renders the view `width_px` wide (the height keeps the view's aspect ratio) at that
  // resolution: VTK renders it in tiles of the window's size, then the result is scaled to
  // the exact width.
  QImage renderImage(int width_px);

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  class Internals;
  std::unique_ptr<Internals> internals_;
};

}  // namespace tankside::gui
