#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "command_line.h"
#include "frame_pair.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli vo PREVIOUS_IMAGE CURRENT_IMAGE [--predict DU,DV[,SIGMA_PX]]\n"
    "                    [--params P.yaml]... [--set key=value]...\n\n"
    "Visual odometry between two downward-camera frames (seed paper section 4). Prints\n"
    "{\"du_px\",\"dv_px\",\"dx_m\",\"dy_m\",\"score\",\"valid\",\"elapsed_ms\",\"method\",\"dtheta_"
    "rad\",\n"
    " \"peak_ratio\",\"texture_dn\",\"covariance_px2\":[uu,uv,vv], \"reason\" when not valid}.\n"
    "du/dv: a floor point at pixel (u, v) of PREVIOUS is at (u + du, v + dv) in CURRENT, full\n"
    "resolution, +u right, +v down, sub-pixel; dx/dy: the vehicle's body-frame motion from\n"
    "vo.scale_m_per_px and vo.camera_axes; score: the normalised cross-correlation peak.\n"
    "A pair that cannot be matched (too little texture, an ambiguous or weak match) prints its\n"
    "result with valid false and exits 1 with the reason on stderr; so do unreadable images\n"
    "and images of different sizes (without a result).\n"
    "--predict DU,DV[,SIGMA_PX]: the shift is known beforehand to within SIGMA_PX (default 1)\n"
    "(refined method): only alignments within 3.72 sigma of it (the 0.999 chi-square gate, 2\n"
    "dof) are considered and alignment also starts there, so that a periodic floor is tracked\n"
    "when the prediction is within a fraction of its period.\n";

// "DU,DV[,SIGMA_PX]" as a prior; UsageError naming the text otherwise.
core::ShiftPrior parsePrior(const std::string& text) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size() || !std::isfinite(value)) {
      throw UsageError("vo: --predict '" + text.substr(0, 60) + "' is not DU,DV[,SIGMA_PX] (finite numbers)");
    }
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() < 2 || values.size() > 3) {
    throw UsageError("vo: --predict takes DU,DV or DU,DV,SIGMA_PX, not " + std::to_string(values.size()) + " numbers");
  }
  const double sigma = values.size() == 3 ? values[2] : 1.0;
  if (!(sigma > 0.0) || sigma > 1000.0) throw UsageError("vo: --predict SIGMA_PX must be in (0, 1000]");
  if (std::abs(values[0]) > 1e5 || std::abs(values[1]) > 1e5) throw UsageError("vo: --predict DU,DV beyond 1e5 px");
  // The 0.999 chi-square quantile of 2 dof is -2 ln(0.001): a radius of 3.72 sigma.
  const double gate_sigmas = std::sqrt(-2.0 * std::log(1.0 - 0.999));
  return core::ShiftPrior{Eigen::Vector2d(values[0], values[1]), gate_sigmas * sigma};
}

}  // namespace

int runVoCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<OptionSpec> specs = parameterOptions();
  specs.push_back({"--predict", true, false});
  CommandLine command_line("vo", specs);
  command_line.parse(args);
  if (command_line.helpRequested()) {
    out << kUsage;
    return kExitOk;
  }
  command_line.requirePositionals(2, 2, "PREVIOUS_IMAGE and CURRENT_IMAGE");
  core::ParameterRegistry registry;
  core::defineCoreParameters(registry);
  applyParameterArguments(command_line, registry);
  const core::VoOptions options = core::voOptionsFrom(registry);
  std::optional<core::ShiftPrior> prior;
  if (const auto text = command_line.value("--predict")) prior = parsePrior(*text);
  const FramePairMeasurement measurement =
      measureFramePair(command_line.positionals()[0], command_line.positionals()[1], options, prior);
  out << measurementJson(measurement, options).dump() << "\n";
  if (!measurement.shift.valid) {
    err << "tankside-cli vo: no valid match: " << measurement.shift.reason << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace tankside::cli
