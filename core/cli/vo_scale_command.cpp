#include <cmath>
#include <ostream>

#include "command_line.h"
#include "input_files.h"
#include "frame_pair.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/params/preset_file.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli vo-scale --distance-m D IMAGE_BEFORE IMAGE_AFTER [--out PRESET.yaml]\n"
    "                             [--params P.yaml]... [--set key=value]...\n\n"
    "Calibrates the visual odometry's scale c (seed paper eq. 14) as the paper does: two\n"
    "downward frames taken D metres apart along a straight line over the floor give\n"
    "c = D / |(du, dv)|. Prints "
    "{\"scale_m_per_px\",\"shift_px\",\"du_px\",\"dv_px\",\"distance_m\",\n"
    "\"score\",\"preset\"}. --out writes a preset with vo.scale_m_per_px set (and any other\n"
    "parameter given that differs from its default). Move the camera at least a few tens of\n"
    "pixels for a precise scale, and less than the template can follow (about a quarter of the\n"
    "frame with the default vo.template_fraction).\n";

}  // namespace

int runVoScaleCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> options = parameterOptions();
  options.push_back({"--distance-m", true, false});
  options.push_back({"--out", true, false});
  CommandLine command_line("vo-scale", options);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(2, 2, "IMAGE_BEFORE and IMAGE_AFTER");
  const auto distance_text = command_line.value("--distance-m");
  if (!distance_text)
    throw UsageError("vo-scale: --distance-m D (metres between the two frames) is required");
  double distance_m = 0.0;
  try {
    std::size_t used = 0;
    distance_m = std::stod(*distance_text, &used);
    if (used != distance_text->size()) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw UsageError("vo-scale: --distance-m '" + *distance_text + "' is not a number");
  }
  if (!(distance_m > 0.0) || !std::isfinite(distance_m)) {
    throw UsageError("vo-scale: --distance-m must be a positive number of metres, not " +
                     *distance_text);
  }

  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  const core::VoOptions vo_options = core::voOptionsFrom(registry);
  const FramePairMeasurement m =
      measureFramePair(command_line.positionals()[0], command_line.positionals()[1], vo_options);
  if (!m.shift.valid) {
    err << "tankside-cli vo-scale: the frames do not match: " << m.shift.reason << "\n";
    return kExitBadInput;
  }
  const double scale = core::scaleFromShift(m.shift.du_px, m.shift.dv_px, distance_m);
  registry.set("vo.scale_m_per_px", scale);
  const auto preset = command_line.value("--out");
  if (preset) core::savePresetFile(registry, *preset, true, inputFiles(command_line));
  out << nlohmann::json{{"scale_m_per_px", scale},
                        {"shift_px", std::hypot(m.shift.du_px, m.shift.dv_px)},
                        {"du_px", m.shift.du_px},
                        {"dv_px", m.shift.dv_px},
                        {"distance_m", distance_m},
                        {"score", m.shift.score},
                        {"preset", preset ? nlohmann::json(*preset) : nlohmann::json(nullptr)}}
             .dump()
      << "\n";
  return kExitOk;
}

}  // namespace tankside::cli
