#include <filesystem>
#include <ostream>

#include <nlohmann/json.hpp>

#include "command_line.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/params/bundled_presets.h"
#include "tankside/core/params/preset_file.h"
#include "tankside/net/link_parameters.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli params [--params P.yaml]... [--set key=value]...\n"
    "                           [--save OUT.yaml] [--changed-only]\n\n"
    "Applies the preset files and assignments in order and prints every parameter as JSON:\n"
    "{\"parameters\":[{\"name\",\"type\",\"value\",\"default\",\"unit\",\"minimum\",\"maximum\",\n"
    "                 \"choices\",\"description\"}, ...]}\n"
    "A bad file or value is refused with FILE:LINE: reason (exit 1). --save writes the result\n"
    "as a preset file (only the values that differ from their defaults with --changed-only).\n"
    "A preset given by name without a path or extension is one shipped with Tankside\n"
    "(under share/tankside/presets):";

nlohmann::json toJson(const core::ParameterValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

}  // namespace

int runParamsCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--save", true, false});
  options.push_back({"--changed-only", false, false});
  CommandLine command_line("params", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    const std::vector<std::string> shipped = core::bundledPresetNames(core::bundledPresetDirectories());
    for (const std::string& name : shipped) out << " " << name;
    out << (shipped.empty() ? " none found.\n" : ".\n");
    return kExitOk;
  }
  command_line.requirePositionals(0, 0, "no positional arguments");

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  net::defineLinkParameters(registry);
  try {
    applyParameterArguments(command_line, registry);
  } catch (const std::exception& e) {
    err << "tankside-cli params: " << e.what() << "\n";
    return kExitBadInput;
  }

  if (const auto path = command_line.value("--save")) {
    std::vector<std::filesystem::path> presets;
    for (const std::string& preset : command_line.values("--params")) {
      presets.push_back(core::resolvePreset(preset, core::bundledPresetDirectories()));
    }
    core::savePresetFile(registry, *path, command_line.has("--changed-only"), presets);
  }

  nlohmann::json list = nlohmann::json::array();
  const auto values = registry.values();
  for (const core::ParameterSpec& spec : registry.specs()) {
    nlohmann::json item;
    item["name"] = spec.name;
    item["type"] = core::parameterTypeName(spec.type);
    item["value"] = toJson(values.at(spec.name));
    item["default"] = toJson(spec.default_value);
    item["unit"] = spec.unit;
    item["minimum"] = spec.minimum ? nlohmann::json(*spec.minimum) : nlohmann::json(nullptr);
    item["maximum"] = spec.maximum ? nlohmann::json(*spec.maximum) : nlohmann::json(nullptr);
    if (spec.sentinel) item["also_accepted"] = *spec.sentinel;
    item["choices"] = spec.choices;
    item["description"] = spec.description;
    list.push_back(std::move(item));
  }
  out << nlohmann::json{{"parameters", list}}.dump() << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
