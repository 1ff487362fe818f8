#include "tankside/core/sim/scenario_loader.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "tankside/core/model/bundled_resources.h"
#include "tankside/core/model/input_file.h"

namespace tankside::core {

namespace {

// The largest magnitude of any number in a scenario (see ScenarioParser::number).
constexpr double kMaxScenarioMagnitude = 1e6;
// Vertices over the wall and every pillar, and waypoints: a tank drawn by hand has tens; the
// geometry's checks compare every edge with every other, so this bounds their cost.
constexpr std::size_t kMaxScenarioVertices = 2000;
constexpr std::size_t kMaxScenarioWaypoints = 2000;

class ScenarioParser {
 public:
  explicit ScenarioParser(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(int line, const std::string& reason) const {
    throw ScenarioError(std::string(source_) + ":" + std::to_string(line) + ": " + excerpt(reason, 180));
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& reason) const {
    fail(node.Mark().line + 1, reason);
  }

  // Refuses any key of `map` outside `allowed`, and any key given twice.
  void requireKeys(const YAML::Node& map, const std::set<std::string>& allowed,
                   const std::string& where) const {
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      if (allowed.count(key) == 0) {
        std::string known;
        for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
        fail(it->first, "unknown key '" + excerpt(key) + "' in " + where + " (known: " + known + ")");
      }
      if (!seen.insert(key).second) fail(it->first, "'" + excerpt(key) + "' given twice");
    }
  }

  double number(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + ": expected a number");
    const std::string& text = node.Scalar();
    double value = 0.0;
    std::size_t used = 0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      fail(node, what + ": '" + excerpt(text) + "' is not a number");
    }
    if (used != text.size()) fail(node, what + ": '" + excerpt(text) + "' is not a number");
    if (!std::isfinite(value)) fail(node, what + ": must be finite");
    // Metres, radians, m/s and seconds alike: a tank is no kilometre wide and no trial lasts
    // weeks, and far beyond this the geometry's products overflow and its checks mislead.
    if (std::abs(value) > kMaxScenarioMagnitude) {
      fail(node, what + ": " + excerpt(text) + " is beyond the limit of 1e6");
    }
    return value;
  }

  Eigen::Vector2d point(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence() || node.size() != 2) fail(node, what + ": expected [x, y]");
    return {number(node[0], what + " x"), number(node[1], what + " y")};
  }

  // A closed ring: at least 3 distinct vertices, the last repeating the first, not crossing
  // itself. Returns it without the repeated vertex.
  Polygon2 ring(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence()) fail(node, what + ": expected a list of [x, y] vertices");
    if (node.size() > kMaxScenarioVertices - vertices_used_) {
      fail(node, what + ": " + std::to_string(node.size()) + " vertices; a scenario holds at most " +
                     std::to_string(kMaxScenarioVertices) + " over its walls and pillars");
    }
    vertices_used_ += node.size();
    Polygon2 vertices;
    for (std::size_t i = 0; i < node.size(); ++i) {
      vertices.push_back(point(node[i], what + " vertex " + std::to_string(i + 1)));
    }
    if (vertices.size() < 2 || (vertices.front() - vertices.back()).norm() > 1e-9) {
      fail(node, what + ": the polygon is open (its last vertex must repeat the first to close it)");
    }
    vertices.pop_back();
    if (vertices.size() < 3) {
      fail(node, what + ": " + std::to_string(vertices.size()) +
                     " vertices; a closed wall needs at least 3");
    }
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if ((vertices[i] - vertices[(i + 1) % vertices.size()]).norm() < 1e-9) {
        fail(node[i + 1], what + ": vertex " + std::to_string(i + 2) + " repeats the one before");
      }
    }
    if (const auto crossing = firstSelfIntersection(vertices)) {
      fail(node[crossing->second], what + ": the polygon intersects itself (edge " +
                                       std::to_string(crossing->first + 1) + " crosses edge " +
                                       std::to_string(crossing->second + 1) + ")");
    }
    if (std::abs(signedArea(vertices)) < 1e-6) fail(node, what + ": the polygon encloses no area");
    return vertices;
  }

  Scenario parse(const YAML::Node& root, const std::string& default_name) const {
    if (!root.IsMap()) fail(root, "a scenario is a mapping (name, walls, start, route, ...)");
    requireKeys(root, {"name", "description", "walls", "pillars", "start", "route", "duration_s", "floor"},
                "the scenario");
    Scenario s;
    s.name = default_name;
    if (root["name"]) {
      if (!root["name"].IsScalar() || root["name"].Scalar().empty()) fail(root["name"], "name: expected text");
      s.name = root["name"].Scalar();
    }
    if (root["description"]) {
      if (!root["description"].IsScalar()) fail(root["description"], "description: expected text");
      s.description = root["description"].Scalar();
    }
    if (!root["walls"]) fail(root, "walls: missing (a closed polygon of [x, y] vertices)");
    s.walls_m = ring(root["walls"], "walls");
    if (const YAML::Node pillars = root["pillars"]) {
      if (!pillars.IsSequence()) fail(pillars, "pillars: expected a list of polygons");
      for (std::size_t i = 0; i < pillars.size(); ++i) {
        s.pillars_m.push_back(ring(pillars[i], "pillar " + std::to_string(i + 1)));
      }
    }
    const YAML::Node start = root["start"];
    if (!start) fail(root, "start: missing ({x_m, y_m, theta_rad})");
    if (!start.IsMap()) fail(start, "start: expected {x_m, y_m, theta_rad}");
    requireKeys(start, {"x_m", "y_m", "theta_rad"}, "start");
    if (!start["x_m"] || !start["y_m"]) fail(start, "start: x_m and y_m are required");
    const double theta = start["theta_rad"] ? number(start["theta_rad"], "start theta_rad") : 0.0;
    s.start = Pose2(number(start["x_m"], "start x_m"), number(start["y_m"], "start y_m"), theta);
    if (const YAML::Node route = root["route"]) {
      if (!route.IsMap()) fail(route, "route: expected {cruise_speed_mps, waypoints}");
      requireKeys(route, {"cruise_speed_mps", "waypoints"}, "route");
      if (route["cruise_speed_mps"]) {
        s.cruise_speed_mps = number(route["cruise_speed_mps"], "route cruise_speed_mps");
        if (s.cruise_speed_mps <= 0.0) fail(route["cruise_speed_mps"], "route cruise_speed_mps must be positive");
      }
      if (const YAML::Node waypoints = route["waypoints"]) {
        if (!waypoints.IsSequence()) fail(waypoints, "route waypoints: expected a list of [x, y]");
        if (waypoints.size() > kMaxScenarioWaypoints) {
          fail(waypoints, "route waypoints: " + std::to_string(waypoints.size()) +
                              " waypoints, beyond the limit of " + std::to_string(kMaxScenarioWaypoints));
        }
        for (std::size_t i = 0; i < waypoints.size(); ++i) {
          const std::string what = "waypoint " + std::to_string(i + 1);
          s.waypoints_m.push_back(point(waypoints[i], what));
          if (!isInOpenWater(s, s.waypoints_m.back())) fail(waypoints[i], what + " is not in open water");
        }
      }
    }
    if (root["duration_s"]) {
      s.duration_s = number(root["duration_s"], "duration_s");
      if (s.duration_s <= 0.0) fail(root["duration_s"], "duration_s must be positive");
    }
    if (const YAML::Node floor = root["floor"]) {
      if (!floor.IsScalar() || (floor.Scalar() != "concrete" && floor.Scalar() != "tiles")) {
        fail(floor, "floor: expected concrete or tiles");
      }
      s.tiled_floor = floor.Scalar() == "tiles";
    }
    if (!isInOpenWater(s, s.start.translation())) fail(start, "start is not in open water");
    try {
      s.check();  // what remains: pillars against the wall and each other
    } catch (const std::invalid_argument& e) {
      fail(root["pillars"] ? root["pillars"] : root, e.what());
    }
    return s;
  }

 private:
  std::string_view source_;
  mutable std::size_t vertices_used_ = 0;  // by the rings parsed so far
};

}  // namespace

Scenario parseScenario(std::string_view text, std::string_view source_name) {
  const ScenarioParser parser(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    parser.fail(e.mark.line + 1, "YAML syntax: " + e.msg);
  }
  const std::string default_name = std::filesystem::path(source_name).stem().string();
  try {
    return parser.parse(root, default_name);
  } catch (const YAML::Exception& e) {
    parser.fail(e.mark.line + 1, "YAML: " + e.msg);
  }
}

Scenario loadScenarioFile(const std::filesystem::path& path) {
  std::string text;
  try {
    text = readInputFile(path, "scenario", kMaxTextFileBytes);
  } catch (const InputFileError& e) {
    throw ScenarioError(e.what());
  }
  return parseScenario(text, path.string());
}

std::filesystem::path resolveScenario(std::string_view name_or_path,
                                      const std::vector<std::filesystem::path>& directories) {
  const std::filesystem::path given(name_or_path);
  std::error_code ec;
  if (std::filesystem::is_regular_file(given, ec)) return given;
  if (std::filesystem::exists(given, ec)) {
    // A directory, FIFO or device by that name: say so rather than "not found".
    try {
      checkInputFile(given, "scenario", kMaxTextFileBytes);
    } catch (const InputFileError& e) {
      throw ScenarioError(e.what());
    }
  }
  std::string looked;
  for (const auto& dir : directories) {
    const std::filesystem::path candidate = dir / (std::string(name_or_path) + ".yaml");
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
    looked += (looked.empty() ? "" : ", ") + candidate.string();
  }
  throw ScenarioError("scenario '" + excerpt(name_or_path) + "' not found (looked at " +
                      (looked.empty() ? std::string("no directories") : looked) + ")");
}

std::vector<std::filesystem::path> bundledScenarioDirectories() {
  return bundledResourceDirectories("scenarios", TANKSIDE_SCENARIO_DIR);
}

}  // namespace tankside::core
