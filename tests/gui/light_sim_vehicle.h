#pragma once
// A light, clean simulated vehicle as a second process (320x240 cameras, no disturbances),
// so that it keeps real time beside the station on two cores and moves exactly as commanded.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "child_process.h"

namespace tankside::gui::testing {

inline std::unique_ptr<tankside::testing::ChildProcess> lightSimVehicle(int port, const std::filesystem::path& dir,
                                                                         const std::string& tag) {
  std::vector<std::string> args = {"vehicle", "--sim", "--bind", "127.0.0.1:" + std::to_string(port),
                                   "--exit-after", "120"};
  for (const char* s : {"sim.realism=clean", "sim.floor.texel_m=0.004", "sim.forward.width_px=320",
                        "sim.forward.height_px=240", "sim.forward.cx_px=160", "sim.forward.cy_px=120",
                        "sim.forward.fx_px=281", "sim.forward.fy_px=280", "sim.downward.width_px=320",
                        "sim.downward.height_px=240", "sim.downward.focal_px=200"}) {
    args.push_back("--set");
    args.push_back(s);
  }
  return std::make_unique<tankside::testing::ChildProcess>(tankside::testing::tanksideCliPath(), args, dir / tag);
}

}  // namespace tankside::gui::testing
