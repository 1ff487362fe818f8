#include "link_arguments.h"

#include "tankside/net/endpoint.h"
#include "tankside/net/link_protocol.h"

namespace tankside::cli {

std::vector<OptionSpec> vehicleLinkOptions() {
  return {{"--bind", true, false}, {"--curve-secret", true, false}, {"--allow", true, false}, {"--name", true, false}};
}

std::vector<OptionSpec> stationLinkOptions() {
  return {{"--connect", true, false}, {"--curve-secret", true, false}, {"--vehicle-key", true, false},
          {"--name", true, false}};
}

net::VehicleServerOptions vehicleServerOptionsFrom(const CommandLine& command_line) {
  net::VehicleServerOptions options;
  const std::string bind = command_line.value("--bind").value_or(std::to_string(net::kDefaultPort));
  options.bind = net::parseEndpoint(bind, net::kDefaultBindHost);
  if (options.bind.host == "localhost") options.bind.host = net::kDefaultBindHost;
  if (const auto name = command_line.value("--name")) options.vehicle_name = *name;
  const auto secret = command_line.value("--curve-secret");
  const auto allow = command_line.value("--allow");
  if (secret.has_value() != allow.has_value()) {
    throw UsageError("vehicle: CURVE needs both --curve-secret VEHICLE_secret and --allow STATIONS");
  }
  if (secret) {
    const net::CurveCertificate cert = net::readCertificate(*secret);
    if (!cert.secret_key) throw net::KeyFileError(*secret + ": a public certificate, where the secret one belongs");
    options.curve = net::CurveKeyPair{cert.public_key, *cert.secret_key};
    options.allowed_stations = net::readAllowList(*allow);
  }
  return options;
}

net::VehicleLinkOptions vehicleLinkOptionsFrom(const CommandLine& command_line, const char* command) {
  net::VehicleLinkOptions options;
  const auto connect = command_line.value("--connect");
  if (!connect) throw UsageError(std::string(command) + ": --connect ENDPOINT is required");
  options.vehicle = net::parseEndpoint(*connect, "localhost");
  if (const auto name = command_line.value("--name")) options.station_name = *name;
  const auto secret = command_line.value("--curve-secret");
  const auto vehicle_key = command_line.value("--vehicle-key");
  if (secret.has_value() != vehicle_key.has_value()) {
    throw UsageError(std::string(command) + ": CURVE needs both --curve-secret STATION_secret and --vehicle-key VEHICLE");
  }
  if (secret) {
    const net::CurveCertificate cert = net::readCertificate(*secret);
    if (!cert.secret_key) throw net::KeyFileError(*secret + ": a public certificate, where the secret one belongs");
    options.curve = net::CurveKeyPair{cert.public_key, *cert.secret_key};
    options.vehicle_public_key = net::readCertificate(*vehicle_key).public_key;
  }
  return options;
}

}  // namespace tankside::cli
