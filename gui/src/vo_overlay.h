#pragma once
// What the downward camera view draws of the visual odometry's last match: where the
// template was taken (dashed) and where the current frame matched it (solid: green when the
// match was used, red when refused), with the correlation score and, for a refusal, why.

#include <vector>

#include <QString>

#include "camera_view.h"
#include "tankside/core/vo/visual_odometry_stage.h"

namespace tankside::gui {

struct VoOverlay {
  std::vector<OverlayRect> rects;
  QString caption;
};

VoOverlay voOverlayFrom(const core::VoFrameResult& result);

}  // namespace tankside::gui
