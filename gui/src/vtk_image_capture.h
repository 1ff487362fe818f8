#pragma once
// Renders a VTK renderer's view at a chosen width, for the PNG export of the map and plots.
// Included only by the VTK views' own .cpp files.

#include <QImage>

class vtkRenderer;

namespace tankside::gui {

// The view `width_px` wide, the height keeping its window's aspect ratio: VTK renders it in
// tiles of the window's size at the next whole magnification (real detail, not an
// enlarged screen grab), then the result is scaled to the exact width.
QImage captureRenderer(vtkRenderer* renderer, int width_px);

}  // namespace tankside::gui
