#pragma once
// Options shared by the commands that speak the vehicle link: the endpoint and CURVE keys.
//   vehicle side: --curve-secret VEHICLE_secret --allow STATIONS_DIR_OR_FILE
//   station side: --curve-secret STATION_secret --vehicle-key VEHICLE (public certificate)

#include <vector>

#include "command_line.h"
#include "tankside/net/vehicle_link.h"
#include "tankside/net/vehicle_server.h"

namespace tankside::cli {

std::vector<OptionSpec> vehicleLinkOptions();  // --bind, --curve-secret, --allow, --name
std::vector<OptionSpec> stationLinkOptions();  // --connect, --curve-secret, --vehicle-key, --name

// Throws UsageError for an incomplete set, net::KeyFileError / EndpointError for bad values.
net::VehicleServerOptions vehicleServerOptionsFrom(const CommandLine& command_line);
net::VehicleLinkOptions vehicleLinkOptionsFrom(const CommandLine& command_line, const char* command);

}  // namespace tankside::cli
