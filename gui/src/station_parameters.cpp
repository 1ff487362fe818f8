#include "station_parameters.h"

#include "tankside/net/pilot_parameters.h"

namespace tankside::gui {

void defineStationParameters(core::ParameterRegistry& registry) {
  using core::ParameterSpec;
  const MapDisplayOptions defaults;
  registry.define(ParameterSpec::real("display.grid_spacing_m", defaults.grid_spacing_m, "m", 0.05,
                                      10.0, "spacing of the map's grid lines"));
  registry.define(ParameterSpec::integer("display.grid_major_every", defaults.major_every, "", 1,
                                         100, "every n-th grid line is drawn stronger"));
  registry.define(ParameterSpec::real("display.grid_extent_m", defaults.grid_extent_m, "m", 1.0,
                                      500.0, "half-width of the grid around the origin"));
  registry.define(ParameterSpec::flag("display.show_legend", defaults.show_legend,
                                      "show the map's scale bar and axis labels"));
  net::definePilotParameters(registry);  // pilot.*: the station's pilot input
}

MapDisplayOptions mapDisplayOptionsFrom(const core::ParameterRegistry& registry) {
  MapDisplayOptions o;
  o.grid_spacing_m = registry.real("display.grid_spacing_m");
  o.major_every = static_cast<int>(registry.integer("display.grid_major_every"));
  o.grid_extent_m = registry.real("display.grid_extent_m");
  o.show_legend = registry.flag("display.show_legend");
  return o;
}

}  // namespace tankside::gui
