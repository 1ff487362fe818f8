#include <ostream>

#include "command_line.h"
#include "frame_pair.h"
#include "parameter_arguments.h"
#include "subcommands.h"
#include "tankside/core/pipeline/core_parameters.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::cli {

namespace {

constexpr const char* kUsage =
    "usage: tankside-cli vo PREVIOUS_IMAGE CURRENT_IMAGE [--params P.yaml]... [--set "
    "key=value]...\n\n"
    "Visual odometry between two downward-camera frames (seed paper section 4). Prints\n"
    "{\"du_px\",\"dv_px\",\"dx_m\",\"dy_m\",\"score\",\"valid\",\"elapsed_ms\",\"method\",\"dtheta_"
    "rad\",\n"
    " \"peak_ratio\",\"texture_dn\",\"covariance_px2\":[uu,uv,vv], \"reason\" when not valid}.\n"
    "du/dv: a floor point at pixel (u, v) of PREVIOUS is at (u + du, v + dv) in CURRENT, full\n"
    "resolution, +u right, +v down, sub-pixel; dx/dy: the vehicle's body-frame motion from\n"
    "vo.scale_m_per_px and vo.camera_axes; score: the normalised cross-correlation peak.\n"
    "A pair that cannot be matched (too little texture, an ambiguous or weak match) prints its\n"
    "result with valid false and exits 1 with the reason on stderr; so do unreadable images\n"
    "and images of different sizes (without a result).\n";

}  // namespace

int runVoCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine command_line("vo", parameterOptions());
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
  const FramePairMeasurement measurement =
      measureFramePair(command_line.positionals()[0], command_line.positionals()[1], options);
  out << measurementJson(measurement, options).dump() << "\n";
  if (!measurement.shift.valid) {
    err << "tankside-cli vo: no valid match: " << measurement.shift.reason << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace tankside::cli
