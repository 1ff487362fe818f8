#include "map_view.h"

#include "vtk_image_capture.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <Eigen/Eigenvalues>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleRubberBand2D.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

namespace tankside::gui {

namespace {

// Colours of the map (RGB in 0..1): a dark water-blue background so that the lines drawn
// later (trajectory, ellipses, particles) stand out.
constexpr double kBackground[3] = {0.07, 0.09, 0.13};
constexpr double kMinorGrid[3] = {0.20, 0.24, 0.30};
constexpr double kMajorGrid[3] = {0.34, 0.40, 0.48};
constexpr double kAxisX[3] = {0.90, 0.30, 0.25};
constexpr double kAxisY[3] = {0.35, 0.85, 0.40};
constexpr double kTank[3] = {0.85, 0.88, 0.92};
constexpr double kVehicle[3] = {0.30, 0.85, 0.95};
constexpr double kTrack[3] = {0.95, 0.65, 0.25};
constexpr double kEstimate[3] = {0.95, 0.35, 0.85};
constexpr double kWarning[3] = {1.00, 0.18, 0.18};  // an estimate not to be trusted
constexpr double kLandmark[3] = {1.00, 0.90, 0.30};
constexpr double kTentative[3] = {0.55, 0.50, 0.30};
constexpr double kParticle[3] = {0.60, 0.75, 1.00};
constexpr double kScan[3] = {0.35, 0.95, 0.55};
constexpr double kScanLine[3] = {0.20, 0.80, 0.95};
constexpr double kCorner[3] = {1.00, 0.45, 0.20};
constexpr double kAssociation[3] = {1.00, 1.00, 1.00};
constexpr int kEllipseSegments = 40;
constexpr std::size_t kMaxParticlesDrawn = 2000;


vtkSmartPointer<vtkActor> makeLineActor(const double color[3], float width) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0], color[1], color[2]);
  actor->GetProperty()->SetLineWidth(width);
  actor->GetProperty()->LightingOff();
  return actor;
}

void addSegment(vtkPoints* points, vtkCellArray* lines, double x0, double y0, double x1,
                double y1, double z) {
  const vtkIdType a = points->InsertNextPoint(x0, y0, z);
  const vtkIdType b = points->InsertNextPoint(x1, y1, z);
  const vtkIdType ids[2] = {a, b};
  lines->InsertNextCell(2, ids);
}

// The 2-sigma ellipse of a 2x2 covariance around `centre`, as line segments.
const core::LandmarkEstimate* landmarkById(const core::Snapshot& snapshot, int id) {
  if (id < 0) return nullptr;
  for (const core::LandmarkEstimate& l : snapshot.landmarks) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

void addEllipse(vtkPoints* points, vtkCellArray* lines, const Eigen::Vector2d& centre, const Eigen::Matrix2d& covariance,
                double z) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(0.5 * (covariance + covariance.transpose()));
  if (solver.info() != Eigen::Success) return;
  const Eigen::Vector2d radii = 2.0 * solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Matrix2d axes = solver.eigenvectors();
  Eigen::Vector2d previous = centre + axes * Eigen::Vector2d(radii.x(), 0.0);
  for (int i = 1; i <= kEllipseSegments; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / kEllipseSegments;
    const Eigen::Vector2d next = centre + axes * Eigen::Vector2d(radii.x() * std::cos(a), radii.y() * std::sin(a));
    addSegment(points, lines, previous.x(), previous.y(), next.x(), next.y(), z);
    previous = next;
  }
}

}  // namespace

class MapView::Internals {
 public:
  // The Qt widget repaints from VTK's last frame, so a changed scene needs a new render.
  // Changes made in one pass of the event loop (vehicle, track, tank) share one render.
  QTimer* render_timer = nullptr;
  void render() {
    if (!render_timer->isActive()) render_timer->start();
  }
  void renderNow() {
    render_timer->stop();
    window->Render();
    widget->update();
  }

  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkSmartPointer<vtkActor> minor_grid = makeLineActor(kMinorGrid, 1.0f);
  vtkSmartPointer<vtkActor> major_grid = makeLineActor(kMajorGrid, 1.5f);
  vtkSmartPointer<vtkActor> axis_x = makeLineActor(kAxisX, 3.0f);
  vtkSmartPointer<vtkActor> axis_y = makeLineActor(kAxisY, 3.0f);
  std::vector<vtkSmartPointer<vtkTextActor>> labels;  // metre marks along the axes
  vtkNew<vtkTextActor> grid_caption;
  vtkSmartPointer<vtkActor> tank = makeLineActor(kTank, 2.5f);
  vtkSmartPointer<vtkActor> vehicle = makeLineActor(kVehicle, 2.5f);
  vtkSmartPointer<vtkActor> track = makeLineActor(kTrack, 2.0f);
  std::vector<Eigen::Vector2d> track_points;
  vtkSmartPointer<vtkActor> estimate = makeLineActor(kEstimate, 2.5f);
  vtkSmartPointer<vtkActor> estimate_track = makeLineActor(kEstimate, 1.5f);
  vtkSmartPointer<vtkActor> pose_ellipse = makeLineActor(kEstimate, 1.5f);
  vtkSmartPointer<vtkActor> landmarks = makeLineActor(kLandmark, 2.0f);
  vtkSmartPointer<vtkActor> tentative = makeLineActor(kTentative, 1.0f);
  vtkSmartPointer<vtkActor> particles = makeLineActor(kParticle, 1.0f);
  std::vector<Eigen::Vector2d> estimate_points;
  std::optional<core::Pose2> drawn_estimate;
  std::size_t landmark_count = 0;
  std::size_t particle_count = 0;
  double effective_sample_size = 0.0;
  vtkNew<vtkTextActor> particle_caption;
  vtkNew<vtkTextActor> consistency_caption;
  std::string consistency_note;
  // Review layers.
  std::vector<vtkSmartPointer<vtkActor>> reference_tracks;
  // Their names in their colours, down the top-left corner.
  std::vector<vtkSmartPointer<vtkTextActor>> reference_legend;
  vtkSmartPointer<vtkActor> scan_points = makeLineActor(kScan, 1.0f);
  vtkSmartPointer<vtkActor> scan_lines = makeLineActor(kScanLine, 2.5f);
  vtkSmartPointer<vtkActor> corners = makeLineActor(kCorner, 2.5f);
  vtkSmartPointer<vtkActor> associations = makeLineActor(kAssociation, 1.0f);
  std::size_t scan_point_count = 0;
  std::size_t scan_line_count = 0;
  std::size_t corner_count = 0;
  std::size_t association_count = 0;
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> tank_bounds;  // min, max corners
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> content_bounds;  // without a tank: what to frame
  MapDisplayOptions options;

  // The cloud coloured by normalised weight, dim blue (least) to bright yellow (most), with
  // the effective sample size of the weights drawn.
  void drawParticles(const std::vector<core::ParticleState>& all) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> vertices;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    colours->SetName("weight");
    const std::size_t stride = std::max<std::size_t>(1, all.size() / kMaxParticlesDrawn);
    double total = 0.0;
    double largest = 0.0;
    for (std::size_t i = 0; i < all.size(); i += stride) {
      total += std::max(0.0, all[i].weight);
      largest = std::max(largest, all[i].weight);
    }
    double sum_sq = 0.0;
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < all.size(); i += stride, ++drawn) {
      const double w = total > 0.0 ? std::max(0.0, all[i].weight) / total : 0.0;
      sum_sq += w * w;
      const double f = largest > 0.0 ? std::clamp(std::max(0.0, all[i].weight) / largest, 0.0, 1.0) : 0.0;
      const Eigen::Vector2d p = all[i].world_from_body.translation();
      const vtkIdType id = points->InsertNextPoint(p.x(), p.y(), 0.045);
      vertices->InsertNextCell(1, &id);
      const unsigned char rgb[3] = {static_cast<unsigned char>(60 + 195 * f), static_cast<unsigned char>(80 + 160 * f),
                                    static_cast<unsigned char>(200 - 150 * f)};
      colours->InsertNextTypedTuple(rgb);
    }
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(points);
    cloud->SetVerts(vertices);
    cloud->GetPointData()->SetScalars(colours);
    auto* mapper = vtkPolyDataMapper::SafeDownCast(particles->GetMapper());
    mapper->SetInputData(cloud);
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
    particle_count = drawn;
    effective_sample_size = sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
    particle_caption->SetVisibility(drawn > 0 ? 1 : 0);
    char caption[96];
    std::snprintf(caption, sizeof caption, "%zu particles, effective sample size %.1f", drawn, effective_sample_size);
    particle_caption->SetInput(caption);
  }

  // The filter's own consistency check, said where the pilot looks at its uncertainty.
  void showConsistency(const core::Snapshot& snapshot) {
    const core::FilterConsistency& c = snapshot.consistency;
    const std::string name = snapshot.filter == "ekf"        ? "EKF"
                             : snapshot.filter == "fastslam" ? "FastSLAM"
                                                             : snapshot.filter;
    char ratios[160] = "";
    std::string text;
    const bool overconfident = c.state == "overconfident";
    if (overconfident) {
      std::snprintf(ratios, sizeof ratios, "innovations %.1fx what its uncertainty explains (bound %.1fx)", c.nis_ratio,
                    c.upper_ratio);
      text = name + " overconfident\n" + ratios + "\nthe ellipses" + (particle_count > 0 ? " and the cloud" : "") +
             " understate its error";
      if (c.recoveries > 0) {
        text += ", widened " + std::to_string(c.recoveries) + (c.recoveries == 1 ? " time" : " times") + " to recover";
      }
    }
    consistency_note = text;
    consistency_caption->SetInput(text.c_str());
    consistency_caption->SetVisibility(consistency_note.empty() ? 0 : 1);
    const double* ellipse = overconfident ? kWarning : kEstimate;
    pose_ellipse->GetProperty()->SetColor(ellipse[0], ellipse[1], ellipse[2]);
    pose_ellipse->GetProperty()->SetLineWidth(overconfident ? 2.5f : 1.5f);
  }

  void rebuildGrid() {
    vtkNew<vtkPoints> minor_points;
    vtkNew<vtkCellArray> minor_lines;
    vtkNew<vtkPoints> major_points;
    vtkNew<vtkCellArray> major_lines;
    const double extent = options.grid_extent_m;
    const double spacing = options.grid_spacing_m;
    const int half_count = static_cast<int>(std::floor(extent / spacing + 1e-9));
    for (int i = -half_count; i <= half_count; ++i) {
      const double c = i * spacing;
      const bool major = i % options.major_every == 0;
      vtkPoints* points = major ? major_points.Get() : minor_points.Get();
      vtkCellArray* lines = major ? major_lines.Get() : minor_lines.Get();
      addSegment(points, lines, c, -extent, c, extent, 0.0);
      addSegment(points, lines, -extent, c, extent, c, 0.0);
    }
    setLines(minor_grid, minor_points, minor_lines);
    setLines(major_grid, major_points, major_lines);

    // World axes: 1 m arrows from the origin, drawn above the grid.
    vtkNew<vtkPoints> xp;
    vtkNew<vtkCellArray> xl;
    addSegment(xp, xl, 0.0, 0.0, 1.0, 0.0, 0.01);
    addSegment(xp, xl, 1.0, 0.0, 0.88, 0.06, 0.01);
    addSegment(xp, xl, 1.0, 0.0, 0.88, -0.06, 0.01);
    setLines(axis_x, xp, xl);
    vtkNew<vtkPoints> yp;
    vtkNew<vtkCellArray> yl;
    addSegment(yp, yl, 0.0, 0.0, 0.0, 1.0, 0.01);
    addSegment(yp, yl, 0.0, 1.0, 0.06, 0.88, 0.01);
    addSegment(yp, yl, 0.0, 1.0, -0.06, 0.88, 0.01);
    setLines(axis_y, yp, yl);

    rebuildLabels();
    grid_caption->SetVisibility(options.show_legend ? 1 : 0);
    char caption[96];
    std::snprintf(caption, sizeof caption, "grid %g m, bold every %g m", spacing,
                  spacing * options.major_every);
    grid_caption->SetInput(caption);
  }

  // Metre marks on the world axes at the bold grid lines, thinned so that they never
  // crowd: they move with the map when it is panned or zoomed.
  void rebuildLabels() {
    for (const auto& label : labels) renderer->RemoveViewProp(label);
    labels.clear();
    if (!options.show_legend) return;
    const double major = options.grid_spacing_m * options.major_every;
    const int count = static_cast<int>(std::floor(options.grid_extent_m / major + 1e-9));
    const int stride = std::max(1, count / 12);
    for (int i = -count; i <= count; i += stride) {
      if (i == 0) continue;
      const double c = i * major;
      char text[32];
      std::snprintf(text, sizeof text, "%g", c);
      addLabel(text, c, -0.04 * major, kAxisX, VTK_TEXT_CENTERED, VTK_TEXT_TOP);
      addLabel(text, -0.04 * major, c, kAxisY, VTK_TEXT_RIGHT, VTK_TEXT_CENTERED);
    }
    addLabel("x [m]", count * major, 0.04 * major, kAxisX, VTK_TEXT_RIGHT, VTK_TEXT_BOTTOM);
    addLabel("y [m]", 0.04 * major, count * major, kAxisY, VTK_TEXT_LEFT, VTK_TEXT_TOP);
  }

  void addLabel(const char* text, double x, double y, const double color[3], int horizontal,
                int vertical) {
    auto label = vtkSmartPointer<vtkTextActor>::New();
    label->SetInput(text);
    label->GetTextProperty()->SetFontSize(12);
    label->GetTextProperty()->SetColor(color[0] * 0.5 + 0.4, color[1] * 0.5 + 0.4,
                                       color[2] * 0.5 + 0.4);
    label->GetTextProperty()->SetJustification(horizontal);
    label->GetTextProperty()->SetVerticalJustification(vertical);
    label->GetPositionCoordinate()->SetCoordinateSystemToWorld();
    label->GetPositionCoordinate()->SetValue(x, y, 0.02);
    renderer->AddViewProp(label);
    labels.push_back(label);
  }

  static void setLines(vtkActor* actor, vtkPoints* points, vtkCellArray* lines) {
    vtkNew<vtkPolyData> data;
    data->SetPoints(points);
    data->SetLines(lines);
    vtkPolyDataMapper::SafeDownCast(actor->GetMapper())->SetInputData(data);
  }

  void fit(double half_width_m, const Eigen::Vector2d& centre = Eigen::Vector2d::Zero()) {
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(centre.x(), centre.y(), 0.0);
    camera->SetPosition(centre.x(), centre.y(), 100.0);
    camera->SetViewUp(0.0, 1.0, 0.0);
    camera->SetParallelScale(half_width_m * 1.1);
    renderer->ResetCameraClippingRange();
  }

  // The camera fitView() last set; while the camera is still there (no pan or zoom since), a
  // change of the view's size fits it again.
  struct FittedCamera {
    double focal_x = 0.0;
    double focal_y = 0.0;
    double parallel_scale = 0.0;
  };
  std::optional<FittedCamera> fitted;

  FittedCamera cameraNow() const {
    vtkCamera* camera = renderer->GetActiveCamera();
    double focal[3] = {0.0, 0.0, 0.0};
    camera->GetFocalPoint(focal);
    return {focal[0], focal[1], camera->GetParallelScale()};
  }

  bool stillFitted() const {
    if (!fitted) return false;
    const FittedCamera now = cameraNow();
    const double tolerance_m = 1e-9 * std::max(1.0, fitted->parallel_scale);
    return std::abs(now.focal_x - fitted->focal_x) <= tolerance_m &&
           std::abs(now.focal_y - fitted->focal_y) <= tolerance_m &&
           std::abs(now.parallel_scale - fitted->parallel_scale) <= tolerance_m;
  }
};

MapView::MapView(QWidget* parent) : QWidget(parent), internals_(std::make_unique<Internals>()) {
  Internals& in = *internals_;
  in.widget = new QVTKOpenGLNativeWidget(this);
  in.render_timer = new QTimer(this);
  in.render_timer->setSingleShot(true);
  in.render_timer->setInterval(0);
  connect(in.render_timer, &QTimer::timeout, this, [this] { internals_->renderNow(); });
  in.widget->setRenderWindow(in.window);
  in.window->AddRenderer(in.renderer);
  in.renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
  in.renderer->AddActor(in.minor_grid);
  in.renderer->AddActor(in.major_grid);
  in.renderer->AddActor(in.axis_x);
  in.renderer->AddActor(in.axis_y);
  in.renderer->AddActor(in.tank);
  in.renderer->AddActor(in.track);
  in.renderer->AddActor(in.vehicle);
  in.vehicle->SetVisibility(0);
  for (vtkActor* a : {in.particles.Get(), in.tentative.Get(), in.landmarks.Get(), in.estimate_track.Get(),
                      in.pose_ellipse.Get(), in.estimate.Get()}) {
    in.renderer->AddActor(a);
  }
  in.particles->GetProperty()->SetPointSize(3.0f);
  for (vtkActor* a : {in.scan_points.Get(), in.scan_lines.Get(), in.corners.Get(), in.associations.Get()}) {
    in.renderer->AddActor(a);
  }
  in.scan_points->GetProperty()->SetPointSize(3.0f);
  in.particle_caption->GetTextProperty()->SetFontSize(14);
  in.particle_caption->GetTextProperty()->SetColor(0.80, 0.84, 0.90);
  in.particle_caption->GetTextProperty()->SetJustificationToRight();
  in.particle_caption->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  in.particle_caption->GetPositionCoordinate()->SetValue(0.985, 0.015);
  in.particle_caption->SetVisibility(0);
  in.renderer->AddViewProp(in.particle_caption);
  in.consistency_caption->GetTextProperty()->SetFontSize(15);
  in.consistency_caption->GetTextProperty()->SetBold(1);
  in.consistency_caption->GetTextProperty()->SetColor(kWarning[0], kWarning[1], kWarning[2]);
  in.consistency_caption->GetTextProperty()->SetJustificationToCentered();
  in.consistency_caption->GetTextProperty()->SetVerticalJustificationToTop();
  in.consistency_caption->GetTextProperty()->SetBackgroundColor(kBackground[0], kBackground[1], kBackground[2]);
  in.consistency_caption->GetTextProperty()->SetBackgroundOpacity(1.0);
  in.consistency_caption->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  in.consistency_caption->GetPositionCoordinate()->SetValue(0.5, 0.975);
  in.consistency_caption->SetVisibility(0);
  in.renderer->AddViewProp(in.consistency_caption);
  in.estimate->SetVisibility(0);

  in.grid_caption->GetTextProperty()->SetFontSize(14);
  in.grid_caption->GetTextProperty()->SetColor(0.80, 0.84, 0.90);
  in.grid_caption->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  in.grid_caption->GetPositionCoordinate()->SetValue(0.015, 0.015);
  in.renderer->AddViewProp(in.grid_caption);

  // Pan with the middle button, zoom with the wheel or a rubber band; never rotate a map.
  vtkNew<vtkInteractorStyleRubberBand2D> style;
  in.window->GetInteractor()->SetInteractorStyle(style);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(in.widget);
  setMinimumSize(320, 240);

  in.rebuildGrid();
  in.fit(4.0);
}

MapView::~MapView() = default;

void MapView::setTank(const std::vector<std::vector<Eigen::Vector2d>>& polygons_m) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  internals_->tank_bounds.reset();
  for (const auto& polygon : polygons_m) {
    for (const auto& p : polygon) {
      auto& b = internals_->tank_bounds;
      if (!b) b.emplace(p, p);
      b->first = b->first.cwiseMin(p);
      b->second = b->second.cwiseMax(p);
    }
    for (std::size_t i = 0; i < polygon.size(); ++i) {  // closed: the last vertex joins the first
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
      if ((a - b).norm() > 0.0) addSegment(points, lines, a.x(), a.y(), b.x(), b.y(), 0.02);
    }
  }
  Internals::setLines(internals_->tank, points, lines);
  fitView();
}

void MapView::setVehiclePose(const core::Pose2& world_from_body) {
  // A 0.3 m arrowhead: the nose on +x, the tail corners behind it.
  const Eigen::Vector2d nose = world_from_body.transformFrom({0.20, 0.0});
  const Eigen::Vector2d left = world_from_body.transformFrom({-0.10, 0.10});
  const Eigen::Vector2d right = world_from_body.transformFrom({-0.10, -0.10});
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  addSegment(points, lines, nose.x(), nose.y(), left.x(), left.y(), 0.04);
  addSegment(points, lines, left.x(), left.y(), right.x(), right.y(), 0.04);
  addSegment(points, lines, right.x(), right.y(), nose.x(), nose.y(), 0.04);
  Internals::setLines(internals_->vehicle, points, lines);
  internals_->vehicle->SetVisibility(1);
  internals_->render();
}

void MapView::setTrack(const std::vector<Eigen::Vector2d>& points_m) {
  auto& track = internals_->track_points;
  track = points_m;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (std::size_t i = 1; i < track.size(); ++i) {
    addSegment(points, lines, track[i - 1].x(), track[i - 1].y(), track[i].x(), track[i].y(), 0.03);
  }
  Internals::setLines(internals_->track, points, lines);
  internals_->render();
}

void MapView::setEstimate(const core::Snapshot& snapshot) {
  Internals& in = *internals_;
  const core::Pose2& pose = snapshot.world_from_body;
  {
    const Eigen::Vector2d nose = pose.transformFrom({0.20, 0.0});
    const Eigen::Vector2d left = pose.transformFrom({-0.10, 0.10});
    const Eigen::Vector2d right = pose.transformFrom({-0.10, -0.10});
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    addSegment(points, lines, nose.x(), nose.y(), left.x(), left.y(), 0.06);
    addSegment(points, lines, left.x(), left.y(), right.x(), right.y(), 0.06);
    addSegment(points, lines, right.x(), right.y(), nose.x(), nose.y(), 0.06);
    Internals::setLines(in.estimate, points, lines);
    in.estimate->SetVisibility(1);
    in.drawn_estimate = pose;
  }
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    addEllipse(points, lines, pose.translation(), snapshot.pose_covariance.topLeftCorner<2, 2>(), 0.06);
    Internals::setLines(in.pose_ellipse, points, lines);
  }
  {
    vtkNew<vtkPoints> permanent_points;
    vtkNew<vtkCellArray> permanent_lines;
    vtkNew<vtkPoints> tentative_points;
    vtkNew<vtkCellArray> tentative_lines;
    for (const core::LandmarkEstimate& l : snapshot.landmarks) {
      vtkPoints* points = l.permanent ? permanent_points.Get() : tentative_points.Get();
      vtkCellArray* lines = l.permanent ? permanent_lines.Get() : tentative_lines.Get();
      const Eigen::Vector2d& p = l.position_m;
      addSegment(points, lines, p.x() - 0.06, p.y(), p.x() + 0.06, p.y(), 0.05);
      addSegment(points, lines, p.x(), p.y() - 0.06, p.x(), p.y() + 0.06, 0.05);
      addEllipse(points, lines, p, l.covariance_m2, 0.05);
    }
    Internals::setLines(in.landmarks, permanent_points, permanent_lines);
    Internals::setLines(in.tentative, tentative_points, tentative_lines);
    in.landmark_count = snapshot.landmarks.size();
  }
  in.drawParticles(snapshot.particles);
  in.showConsistency(snapshot);
  in.render();
}

void MapView::setEstimatedTrack(const std::vector<Eigen::Vector2d>& points_m) {
  Internals& in = *internals_;
  in.estimate_points = points_m;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  const auto& track = in.estimate_points;
  for (std::size_t i = 1; i < track.size(); ++i) {
    addSegment(points, lines, track[i - 1].x(), track[i - 1].y(), track[i].x(), track[i].y(), 0.05);
  }
  Internals::setLines(in.estimate_track, points, lines);
  in.render();
}

std::optional<core::Pose2> MapView::drawnEstimate() const { return internals_->drawn_estimate; }

void MapView::clearEstimate() {
  Internals& in = *internals_;
  in.estimate_points.clear();
  in.drawn_estimate.reset();
  in.landmark_count = 0;
  in.particle_count = 0;
  in.effective_sample_size = 0.0;
  in.particle_caption->SetVisibility(0);
  in.showConsistency(core::Snapshot{});
  for (vtkActor* a : {in.estimate_track.Get(), in.pose_ellipse.Get(), in.landmarks.Get(), in.tentative.Get(),
                      in.particles.Get()}) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    Internals::setLines(a, points, lines);
  }
  in.estimate->SetVisibility(0);
  in.render();
}

std::size_t MapView::estimateTrackLength() const { return internals_->estimate_points.size(); }
std::size_t MapView::drawnLandmarks() const { return internals_->landmark_count; }
std::size_t MapView::drawnParticles() const { return internals_->particle_count; }
double MapView::drawnEffectiveSampleSize() const { return internals_->effective_sample_size; }
std::string MapView::drawnConsistencyNote() const { return internals_->consistency_note; }

std::size_t MapView::trackLength() const { return internals_->track_points.size(); }

void MapView::setDisplayOptions(const MapDisplayOptions& options) {
  internals_->options = options;
  internals_->rebuildGrid();
  internals_->render();
}

const MapDisplayOptions& MapView::displayOptions() const { return internals_->options; }

void MapView::setContentExtent(const std::optional<Extent>& extent) {
  internals_->content_bounds.reset();
  if (extent) internals_->content_bounds.emplace(extent->min_m, extent->max_m);
}

MapView::Extent MapView::framedExtent() const {
  vtkCamera* camera = internals_->renderer->GetActiveCamera();
  double focal[3] = {0.0, 0.0, 0.0};
  camera->GetFocalPoint(focal);
  const double half_height = camera->GetParallelScale();
  const double aspect = height() > 0 ? static_cast<double>(width()) / height() : 1.0;
  const Eigen::Vector2d half(half_height * aspect, half_height);
  const Eigen::Vector2d centre(focal[0], focal[1]);
  return {centre - half, centre + half};
}

void MapView::fitView() {
  const auto& b = internals_->tank_bounds ? internals_->tank_bounds : internals_->content_bounds;
  if (b) {
    const Eigen::Vector2d size = b->second - b->first;
    // The parallel scale is half the view's height in metres: the tank's half height, or its
    // half width over the view's aspect when the view is narrower than the tank, plus a margin.
    const double aspect = height() > 0 ? std::max(0.1, static_cast<double>(width()) / height()) : 1.0;
    internals_->fit(std::max(0.5 * size.y(), 0.5 * size.x() / aspect) + 0.3, 0.5 * (b->first + b->second));
  } else {
    internals_->fit(internals_->options.grid_extent_m);
  }
  internals_->fitted = internals_->cameraNow();
  internals_->render();
}

bool MapView::keepsFitting() const { return internals_->stillFitted(); }

void MapView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // A re-layout (a dock moved, the window resized) would otherwise leave the tank cut off or
  // lost in a corner; a view the user has panned or zoomed is left as it is.
  if (internals_->stillFitted()) fitView();
}

QImage MapView::grabRendered() {
  internals_->renderNow();
  return internals_->widget->grabFramebuffer();
}

void MapView::setReferenceTracks(const std::vector<MapTrackLayer>& tracks) {
  Internals& in = *internals_;
  for (const auto& actor : in.reference_tracks) in.renderer->RemoveActor(actor);
  in.reference_tracks.clear();
  for (const auto& label : in.reference_legend) in.renderer->RemoveViewProp(label);
  in.reference_legend.clear();
  for (const MapTrackLayer& track : tracks) {
    const double colour[3] = {track.colour.redF(), track.colour.greenF(), track.colour.blueF()};
    auto actor = makeLineActor(colour, 1.5f);
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    for (std::size_t i = 1; i < track.points_m.size(); ++i) {
      const Eigen::Vector2d& a = track.points_m[i - 1];
      const Eigen::Vector2d& b = track.points_m[i];
      addSegment(points, lines, a.x(), a.y(), b.x(), b.y(), 0.035);
    }
    Internals::setLines(actor, points, lines);
    in.renderer->AddActor(actor);
    in.reference_tracks.push_back(actor);
    auto label = vtkSmartPointer<vtkTextActor>::New();
    label->SetInput(track.label.c_str());
    label->GetTextProperty()->SetFontSize(13);
    label->GetTextProperty()->SetColor(colour);
    label->GetTextProperty()->SetVerticalJustificationToTop();
    label->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    label->GetPositionCoordinate()->SetValue(0.015, 0.985 - 0.035 * static_cast<double>(in.reference_legend.size()));
    in.renderer->AddViewProp(label);
    in.reference_legend.push_back(label);
  }
  in.render();
}

std::size_t MapView::drawnReferenceTracks() const { return internals_->reference_tracks.size(); }

void MapView::setCurrentStep(const core::Snapshot& snapshot) {
  Internals& in = *internals_;
  const core::Pose2& pose = snapshot.world_from_body;
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> vertices;
    for (std::size_t i = 0; i < snapshot.scan.readings.size(); ++i) {
      if (!snapshot.scan.readings[i].valid) continue;
      const Eigen::Vector2d p = pose.transformFrom(snapshot.scan.pointOf(i));
      const vtkIdType id = points->InsertNextPoint(p.x(), p.y(), 0.07);
      vertices->InsertNextCell(1, &id);
    }
    in.scan_point_count = static_cast<std::size_t>(points->GetNumberOfPoints());
    vtkNew<vtkPolyData> scan;
    scan->SetPoints(points);
    scan->SetVerts(vertices);
    vtkPolyDataMapper::SafeDownCast(in.scan_points->GetMapper())->SetInputData(scan);
  }
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    for (const core::LineFeature& l : snapshot.lines) {
      const Eigen::Vector2d a = pose.transformFrom(l.start_m);
      const Eigen::Vector2d b = pose.transformFrom(l.end_m);
      addSegment(points, lines, a.x(), a.y(), b.x(), b.y(), 0.075);
    }
    Internals::setLines(in.scan_lines, points, lines);
    in.scan_line_count = snapshot.lines.size();
  }
  {
    vtkNew<vtkPoints> corner_points;
    vtkNew<vtkCellArray> corner_lines;
    vtkNew<vtkPoints> link_points;
    vtkNew<vtkCellArray> link_lines;
    std::size_t links = 0;
    for (const core::CornerFeature& c : snapshot.corners) {
      const Eigen::Vector2d p = pose.transformFrom(c.position_m);
      // A diamond marks the corner.
      const double r = 0.06;
      addSegment(corner_points, corner_lines, p.x() - r, p.y(), p.x(), p.y() + r, 0.08);
      addSegment(corner_points, corner_lines, p.x(), p.y() + r, p.x() + r, p.y(), 0.08);
      addSegment(corner_points, corner_lines, p.x() + r, p.y(), p.x(), p.y() - r, 0.08);
      addSegment(corner_points, corner_lines, p.x(), p.y() - r, p.x() - r, p.y(), 0.08);
      if (c.associated_landmark < 0 || !snapshot.links.empty()) continue;
      if (const core::LandmarkEstimate* l = landmarkById(snapshot, c.associated_landmark)) {
        addSegment(link_points, link_lines, p.x(), p.y(), l->position_m.x(), l->position_m.y(), 0.08);
        ++links;
      }
    }
    // The step's pairings, where the filter reports them: from where the observation puts the
    // landmark (the body-frame range and bearing at the estimated pose) to the landmark.
    for (const core::AssociationLink& link : snapshot.links) {
      const core::LandmarkEstimate* l = landmarkById(snapshot, link.landmark_id);
      if (l == nullptr) continue;
      const Eigen::Vector2d seen = pose.transformFrom(
          Eigen::Vector2d(link.range_m * std::cos(link.bearing_rad), link.range_m * std::sin(link.bearing_rad)));
      addSegment(link_points, link_lines, seen.x(), seen.y(), l->position_m.x(), l->position_m.y(), 0.08);
      ++links;
    }
    Internals::setLines(in.corners, corner_points, corner_lines);
    Internals::setLines(in.associations, link_points, link_lines);
    in.corner_count = snapshot.corners.size();
    in.association_count = links;
  }
  in.render();
}

void MapView::clearCurrentStep() {
  core::Snapshot empty;
  setCurrentStep(empty);
}

std::size_t MapView::drawnScanPoints() const { return internals_->scan_point_count; }
std::size_t MapView::drawnScanLines() const { return internals_->scan_line_count; }
std::size_t MapView::drawnCorners() const { return internals_->corner_count; }
std::size_t MapView::drawnAssociations() const { return internals_->association_count; }

QImage MapView::renderImage(int width_px) {
  Internals& in = *internals_;
  in.renderNow();
  QImage image = captureRenderer(in.renderer, width_px);
  in.render();  // the window shows its normal view again
  return image;
}

}  // namespace tankside::gui
