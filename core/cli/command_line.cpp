#include "command_line.h"

#include "tankside/core/model/input_file.h"

#include <algorithm>

namespace tankside::cli {

CommandLine::CommandLine(std::string command, std::vector<OptionSpec> options)
    : command_(std::move(command)), options_(std::move(options)) {}

const OptionSpec* CommandLine::find(const std::string& name) const {
  const auto it = std::find_if(options_.begin(), options_.end(),
                               [&](const OptionSpec& o) { return o.name == name; });
  return it == options_.end() ? nullptr : &*it;
}

void CommandLine::parse(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    if (arg == "--help" || arg == "-h") {
      help_ = true;
      continue;
    }
    if (arg == "--") {
      positionals_.insert(positionals_.end(), args.begin() + static_cast<long>(i) + 1, args.end());
      break;
    }
    if (arg.size() < 2 || arg.rfind("--", 0) != 0) {
      if (arg.size() > 1 && arg[0] == '-' && !(arg[1] >= '0' && arg[1] <= '9')) {
        throw UsageError(command_ + ": unknown option '" + core::excerpt(arg) + "'");
      }
      positionals_.push_back(arg);
      continue;
    }
    std::optional<std::string> inline_value;
    if (const auto eq = arg.find('='); eq != std::string::npos) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    const OptionSpec* spec = find(arg);
    if (spec == nullptr) throw UsageError(command_ + ": unknown option '" + core::excerpt(arg) + "'");
    std::string value;
    if (spec->takes_value) {
      if (inline_value) {
        value = *inline_value;
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        throw UsageError(command_ + ": " + arg + " needs a value");
      }
    } else if (inline_value) {
      throw UsageError(command_ + ": " + arg + " takes no value");
    }
    auto& list = given_[arg];
    if (!list.empty() && !spec->repeatable) {
      throw UsageError(command_ + ": " + arg + " given more than once");
    }
    list.push_back(value);
  }
}

bool CommandLine::has(const std::string& name) const { return given_.count(name) != 0; }

std::optional<std::string> CommandLine::value(const std::string& name) const {
  const auto it = given_.find(name);
  if (it == given_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> CommandLine::values(const std::string& name) const {
  const auto it = given_.find(name);
  return it == given_.end() ? std::vector<std::string>{} : it->second;
}

void CommandLine::requirePositionals(std::size_t min, std::size_t max,
                                     const std::string& what) const {
  if (positionals_.size() < min || positionals_.size() > max) {
    throw UsageError(command_ + ": expected " + what + ", got " +
                     std::to_string(positionals_.size()) + " argument(s)");
  }
}

}  // namespace tankside::cli
