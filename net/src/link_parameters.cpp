#include "tankside/net/link_parameters.h"

namespace tankside::net {

void defineLinkParameters(core::ParameterRegistry& registry) {
  registry.define(core::ParameterSpec::real(
      "link.command_timeout_s", 0.5, "s", 0.05, 10.0,
      "the vehicle sets zero thrust when no pilot set-point arrived for this long while piloted"));
  registry.define(core::ParameterSpec::integer("link.jpeg_quality", 85, "", 10, 100,
                                               "JPEG quality of the camera frames the vehicle sends"));
}

LinkParameters linkParametersFrom(const core::ParameterRegistry& registry) {
  LinkParameters p;
  p.command_timeout_s = registry.real("link.command_timeout_s");
  p.jpeg_quality = static_cast<int>(registry.integer("link.jpeg_quality"));
  return p;
}

}  // namespace tankside::net
