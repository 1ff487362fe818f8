#pragma once
// tankside-cli as a function, so tests run it in-process with their own streams.

#include <iosfwd>
#include <string>
#include <vector>

namespace tankside::cli {

// args excludes the program name. Returns the process exit code (0 ok, 1 bad input,
// 2 bad usage). Never throws.
int runCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace tankside::cli
