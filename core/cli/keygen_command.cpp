#include <filesystem>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "subcommands.h"
#include "tankside/net/curve_keys.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli keygen NAME [--force]\n\n"
    "Writes a CURVE key pair for the vehicle link in ZeroMQ's certificate format: NAME, the\n"
    "public certificate (give it to the other side: a vehicle's to its stations, for\n"
    "--vehicle-key; a station's to the vehicle's allow-list directory, for --allow), and\n"
    "NAME_secret (keep it; mode 0600). Existing files are kept unless --force.\n\n"
    "Prints one JSON object: {\"public\",\"secret\",\"public_key\"}.\n";

}  // namespace

int runKeygenCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine command_line("keygen", {{"--force", false, false}});
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(1, 1, "one NAME");
  const std::filesystem::path base = command_line.positionals()[0];
  std::filesystem::path secret = base;
  secret += "_secret";
  if (!command_line.has("--force") && (std::filesystem::exists(base) || std::filesystem::exists(secret))) {
    err << "tankside-cli keygen: " << base.string() << " or its _secret exists; --force replaces them\n";
    return kExitBadInput;
  }
  const net::CurveKeyPair keys = net::generateCurveKeyPair();
  net::writeCertificates(base, keys, base.filename().string());
  out << nlohmann::json{{"public", base.string()}, {"secret", secret.string()}, {"public_key", keys.public_key}}.dump()
      << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
