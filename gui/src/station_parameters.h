#pragma once
// Parameters of the station's own display (`display.*`), beside the core's parameters in the
// same registry, so the panel, presets and --set treat them alike.

#include "tankside/core/params/parameter_registry.h"

namespace tankside::gui {

void defineStationParameters(core::ParameterRegistry& registry);

struct MapDisplayOptions {
  double grid_spacing_m = 0.5;   // minor grid lines
  int major_every = 2;           // every n-th grid line is drawn stronger
  double grid_extent_m = 10.0;   // grid half-width around the origin
  bool show_legend = true;       // scale bar and axis labels
};

MapDisplayOptions mapDisplayOptionsFrom(const core::ParameterRegistry& registry);

}  // namespace tankside::gui
