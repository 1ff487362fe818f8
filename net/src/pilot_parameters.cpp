#include "tankside/net/pilot_parameters.h"

namespace tankside::net {

void definePilotParameters(core::ParameterRegistry& registry) {
  using core::ParameterSpec;
  const PilotInputOptions d;
  registry.define(ParameterSpec::real("pilot.deadband", d.deadband, "", 0.0, 0.45,
                                      "stick deflection below this is taken as zero"));
  registry.define(ParameterSpec::real("pilot.expo", d.expo, "", 0.0, 1.0,
                                      "0: linear response, 1: cubic (fine control near the centre)"));
  registry.define(ParameterSpec::real("pilot.max_surge", d.max_surge, "", 0.05, 1.0,
                                      "surge set-point at full deflection, a fraction of full thrust"));
  registry.define(ParameterSpec::real("pilot.max_sway", d.max_sway, "", 0.05, 1.0,
                                      "sway set-point at full deflection, a fraction of full thrust"));
  registry.define(ParameterSpec::real("pilot.max_yaw_rate", d.max_yaw_rate, "", 0.05, 1.0,
                                      "yaw-rate set-point at full deflection, a fraction of the full turn rate"));
  registry.define(ParameterSpec::real("pilot.send_rate_hz", d.send_rate_hz, "Hz", 5.0, 50.0,
                                      "set-points sent per second while piloting (the vehicle stops after "
                                      "link.command_timeout_s without one)"));
}

PilotInputOptions pilotInputOptionsFrom(const core::ParameterRegistry& registry) {
  PilotInputOptions o;
  o.deadband = registry.real("pilot.deadband");
  o.expo = registry.real("pilot.expo");
  o.max_surge = registry.real("pilot.max_surge");
  o.max_sway = registry.real("pilot.max_sway");
  o.max_yaw_rate = registry.real("pilot.max_yaw_rate");
  o.send_rate_hz = registry.real("pilot.send_rate_hz");
  return o;
}

}  // namespace tankside::net
