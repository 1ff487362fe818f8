#pragma once
// The tank's outline as a mission log carries it: tankside.TankOutline on /tank/outline
// (written by `tankside-cli sim` and every recorder that knows the tank), or else the outline
// of the vehicle's description on /vehicle/description (a log recorded from a live link).
// World frame, metres: closed polygons, the outer wall first, then each pillar.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tankside/core/log/mcap_reader.h"

namespace tankside::core::log {

// The first usable outline; empty when the log has none. Messages that do not decode, or
// whose polygons have fewer than three finite vertices, are skipped, each with a line in
// `problems` naming its file offset and why.
std::vector<std::vector<Eigen::Vector2d>> readLoggedTankOutline(const McapReader& reader,
                                                                std::vector<std::string>* problems);

}  // namespace tankside::core::log
