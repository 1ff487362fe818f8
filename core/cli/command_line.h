#pragma once
// Argument parsing shared by the tankside-cli subcommands.
//
// Each subcommand declares its options; parse() splits the arguments into positionals,
// single-valued options, repeated options and flags, and throws UsageError (exit code 2)
// for anything it does not recognise.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tankside::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;  // "--calib"
  bool takes_value = true;
  bool repeatable = false;
};

class CommandLine {
 public:
  CommandLine(std::string command, std::vector<OptionSpec> options);

  // Throws UsageError naming the offending argument. "--help" is always accepted.
  void parse(const std::vector<std::string>& args);

  bool helpRequested() const { return help_; }
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool has(const std::string& name) const;
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;  // repeatable options

  // Throws UsageError unless there are between min and max positionals.
  void requirePositionals(std::size_t min, std::size_t max, const std::string& what) const;

 private:
  const OptionSpec* find(const std::string& name) const;

  std::string command_;
  std::vector<OptionSpec> options_;
  bool help_ = false;
  std::vector<std::string> positionals_;
  std::map<std::string, std::vector<std::string>> given_;
};

}  // namespace tankside::cli
