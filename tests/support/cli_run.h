#pragma once
// Runs tankside-cli in-process, as the CLI tests call it.

#include <sstream>
#include <string>
#include <vector>

#include "cli_app.h"

namespace tankside::cli {

struct Result {
  int code;
  std::string out;
  std::string err;
};

inline Result run(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = runCli(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace tankside::cli
