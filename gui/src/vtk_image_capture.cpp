#include "vtk_image_capture.h"

#include <algorithm>
#include <cmath>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderLargeImage.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

namespace tankside::gui {

QImage captureRenderer(vtkRenderer* renderer, int width_px) {
  width_px = std::max(1, width_px);
  const int* size = renderer->GetRenderWindow()->GetSize();
  const int window_w = std::max(1, size[0]);
  const int window_h = std::max(1, size[1]);
  const int magnification = std::max(1, static_cast<int>(std::ceil(static_cast<double>(width_px) / window_w)));
  vtkNew<vtkRenderLargeImage> large;
  large->SetInput(renderer);
  large->SetMagnification(magnification);
  large->Update();
  vtkImageData* image = large->GetOutput();
  int dims[3] = {0, 0, 0};
  image->GetDimensions(dims);
  QImage tiled(std::max(1, dims[0]), std::max(1, dims[1]), QImage::Format_RGB888);
  tiled.fill(Qt::black);
  const auto* pixels = static_cast<const unsigned char*>(image->GetScalarPointer());
  const int components = image->GetNumberOfScalarComponents();
  if (pixels != nullptr && components > 0) {
    for (int y = 0; y < dims[1]; ++y) {
      unsigned char* row = tiled.scanLine(dims[1] - 1 - y);  // VTK's rows run bottom-up
      for (int x = 0; x < dims[0]; ++x) {
        const unsigned char* p = pixels + (static_cast<std::size_t>(y) * dims[0] + x) * components;
        for (int c = 0; c < 3; ++c) row[3 * x + c] = p[std::min(c, components - 1)];
      }
    }
  }
  const int height_px = std::max(1, static_cast<int>(std::lround(static_cast<double>(width_px) * window_h / window_w)));
  return tiled.scaled(width_px, height_px, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
}

}  // namespace tankside::gui
