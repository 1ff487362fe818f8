#include "tankside/core/log/logged_tank_outline.h"

#include <cmath>

#include "tankside/core/log/mission_topics.h"
#include "tankside/tank.pb.h"

namespace tankside::core::log {

namespace {

using Outline = std::vector<std::vector<Eigen::Vector2d>>;

// The outline on `topic`, or empty.
Outline readFrom(const McapReader& reader, const std::string& topic,
                 std::vector<std::string>* problems) {
  Outline found;
  McapReadOptions options;
  options.topics = {topic};
  auto complain = [&](const McapMessageView& m, const std::string& why) {
    if (problems != nullptr)
      problems->push_back("offset " + std::to_string(m.source_offset) + ": " + topic + ": " + why);
  };
  const McapReadReport report = reader.readMessages(options, [&](const McapMessageView& m) {
    tankside::TankOutline outline;
    if (!outline.ParseFromArray(m.data, static_cast<int>(m.size))) {
      complain(m, "not a tank outline message");
      return true;
    }
    if (outline.polygons_size() == 0) return true;  // a description without a tank (hardware)
    Outline polygons;
    for (int i = 0; i < outline.polygons_size(); ++i) {
      std::vector<Eigen::Vector2d> polygon;
      for (const tankside::Pose2& v : outline.polygons(i).vertices()) {
        if (!std::isfinite(v.x_m()) || !std::isfinite(v.y_m())) {
          complain(m, "polygon " + std::to_string(i) + " has a vertex that is not finite");
          return true;
        }
        polygon.emplace_back(v.x_m(), v.y_m());
      }
      if (polygon.size() < 3) {
        complain(m, "polygon " + std::to_string(i) + " has " + std::to_string(polygon.size()) +
                        " vertices, fewer than 3");
        return true;
      }
      polygons.push_back(std::move(polygon));
    }
    found = std::move(polygons);
    return false;  // the first good one is enough
  });
  if (problems != nullptr) {
    for (const McapProblem& p : report.problems) problems->push_back(p.toString());
  }
  return found;
}

}  // namespace

std::vector<std::vector<Eigen::Vector2d>> readLoggedTankOutline(
    const McapReader& reader, std::vector<std::string>* problems) {
  Outline outline = readFrom(reader, kTankOutlineTopic, problems);
  if (outline.empty()) outline = readFrom(reader, kVehicleDescriptionTopic, problems);
  return outline;
}

}  // namespace tankside::core::log
