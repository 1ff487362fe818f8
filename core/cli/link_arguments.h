#pragma once
// Options shared by the commands that speak the vehicle link: the endpoint and CURVE keys.
//   vehicle side: --curve-secret VEHICLE_secret --allow STATIONS_DIR_OR_FILE
//   station side: --curve-secret STATION_secret --vehicle-key VEHICLE (public certificate)

#include <iosfwd>
#include <memory>
#include <vector>

#include "command_line.h"
#include "tankside/core/logging/logger.h"
#include "tankside/net/vehicle_link.h"
#include "tankside/net/vehicle_server.h"

namespace tankside::cli {

std::vector<OptionSpec> vehicleLinkOptions();  // --bind, --curve-secret, --allow, --name
std::vector<OptionSpec> stationLinkOptions();  // --connect, --curve-secret, --vehicle-key, --name

// Throws UsageError for an incomplete set, net::KeyFileError / EndpointError for bad values.
net::VehicleServerOptions vehicleServerOptionsFrom(const CommandLine& command_line);
net::VehicleLinkOptions vehicleLinkOptionsFrom(const CommandLine& command_line, const char* command);

// The process logger's records (the link's warnings: malformed messages, link lost...) on
// `err` while the guard lives.
class LogToStream {
 public:
  explicit LogToStream(std::ostream& err) : sink_(std::make_shared<core::StreamLogSink>(err)) {
    core::processLogger().addSink(sink_);
  }
  ~LogToStream() { core::processLogger().removeSink(sink_); }
  LogToStream(const LogToStream&) = delete;
  LogToStream& operator=(const LogToStream&) = delete;

 private:
  std::shared_ptr<core::StreamLogSink> sink_;
};

}  // namespace tankside::cli
