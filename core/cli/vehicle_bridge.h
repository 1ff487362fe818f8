#pragma once
// `tankside-cli vehicle --forward-camera ... --down-camera ... --compass ...`: real cameras
// and a real compass published over the vehicle link.

#include <iosfwd>

#include "command_line.h"

namespace tankside::cli {

int runHardwareVehicle(const CommandLine& command_line, std::ostream& out, std::ostream& err);

}  // namespace tankside::cli
