#pragma once
// Scenario files (YAML), as users write them to add their own tank:
//
//   name: paper-room                      # optional; defaults to the file's stem
//   description: the seed paper's room    # optional
//   walls:                                # a closed ring: the last vertex repeats the first
//     - [0.0, 0.0]
//     - [3.5, 0.0]
//     - [3.5, 3.0]
//     - [0.0, 3.0]
//     - [0.0, 0.0]
//   pillars:                              # optional; each a closed ring like walls
//     - [[1.0, 1.0], [1.4, 1.0], [1.4, 1.4], [1.0, 1.4], [1.0, 1.0]]
//   start: {x_m: 0.6, y_m: 0.6, theta_rad: 0.0}
//   route:
//     cruise_speed_mps: 0.1
//     waypoints: [[2.9, 0.6], [2.9, 2.4]]
//   duration_s: 150
//   floor: tiles                          # optional: concrete (default) or tiles (a pool)
//
// A file that cannot be used (YAML syntax, an unknown key, an open or self-intersecting
// polygon, fewer than 3 vertices, a start or waypoint in a wall, ...) is refused with
// "FILE:LINE: reason"; nothing is half-loaded.

#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "tankside/core/sim/scenario.h"

namespace tankside::core {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `source_name` names the text in messages (the file path) and gives the default name.
Scenario parseScenario(std::string_view text, std::string_view source_name);

Scenario loadScenarioFile(const std::filesystem::path& path);

// A scenario argument as given on the command line: an existing file path is used as it is;
// otherwise NAME is looked up as NAME.yaml in each directory in order. Throws ScenarioError
// listing where it looked.
std::filesystem::path resolveScenario(std::string_view name_or_path,
                                      const std::vector<std::filesystem::path>& directories);

// Where the bundled scenarios (resources/scenarios/*.yaml) are, in the order to look: beside
// the running program when it is installed (../share/tankside/scenarios, ./scenarios), then
// the source tree it was built from. For resolveScenario().
std::vector<std::filesystem::path> bundledScenarioDirectories();

}  // namespace tankside::core
