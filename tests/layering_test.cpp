// The dependency rules, checked on the sources; a violation names the file and line:
// - core includes no Qt, VTK or ZeroMQ header, net no Qt or VTK header, net's public headers
//   no ZeroMQ header; core includes nothing of net or gui, net nothing of gui;
// - inside core, each module includes only the modules below it in the order that
//   architecture.md draws (kModuleOrder below), so there is no cycle between modules, and no
//   module includes the command line's sources (core/cli).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_output.h"

namespace {
using tankside::testing::testOutputDirectory;


namespace fs = std::filesystem;

enum Forbidden { kQt = 1, kVtk = 2, kZmq = 4 };

// The forbidden families an #include line pulls in (0 for none).
int forbiddenFamilies(const std::string& line) {
  static const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::smatch m;
  if (!std::regex_search(line, m, include_re)) return 0;
  const std::string header = m[1].str();
  const std::string base = header.substr(header.rfind('/') == std::string::npos ? 0 : header.rfind('/') + 1);
  int families = 0;
  // Qt: <QWidget>, <QtCore/QObject>, <qglobal.h>, <QVTKOpenGLNativeWidget.h>.
  if (std::regex_match(base, std::regex(R"(Q[A-Za-z0-9]+(\.h)?)")) ||
      std::regex_match(header, std::regex(R"(Qt[A-Za-z]+/.*)")) ||
      std::regex_match(base, std::regex(R"(q[a-z]+\.h)"))) {
    families |= kQt;
  }
  if (std::regex_match(base, std::regex(R"(vtk[A-Za-z0-9_]*\.h)")) ||
      std::regex_match(base, std::regex(R"(QVTK[A-Za-z0-9]*\.h)"))) {
    families |= kVtk;
  }
  if (std::regex_match(base, std::regex(R"(zmq(\.h|\.hpp|_addon\.hpp)?)"))) families |= kZmq;
  return families;
}

std::vector<std::string> violations(const fs::path& root, int forbidden) {
  std::vector<std::string> found;
  if (!fs::exists(root)) return found;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const auto ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".hpp" && ext != ".cpp" && ext != ".cc" && ext != ".in") continue;
    std::ifstream in(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (forbiddenFamilies(line) & forbidden) {
        found.push_back(entry.path().string() + ":" + std::to_string(number) + ": " + line);
      }
    }
  }
  return found;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(Layering, DetectorRecognisesEachFamily) {
  EXPECT_EQ(forbiddenFamilies("#include <QWidget>"), kQt);
  EXPECT_EQ(forbiddenFamilies("#include <QtCore/QObject>"), kQt);
  EXPECT_EQ(forbiddenFamilies("  #  include \"qglobal.h\""), kQt);
  EXPECT_EQ(forbiddenFamilies("#include <vtkRenderer.h>"), kVtk);
  EXPECT_EQ(forbiddenFamilies("#include <QVTKOpenGLNativeWidget.h>") & kVtk, kVtk);
  EXPECT_EQ(forbiddenFamilies("#include <zmq.hpp>"), kZmq);
  EXPECT_EQ(forbiddenFamilies("#include <zmq.h>"), kZmq);
  EXPECT_EQ(forbiddenFamilies("#include <Eigen/Core>"), 0);
  EXPECT_EQ(forbiddenFamilies("#include <opencv2/core.hpp>"), 0);
  EXPECT_EQ(forbiddenFamilies("#include \"tankside/core/model/pose2.h\""), 0);
  EXPECT_EQ(forbiddenFamilies("// mentions QWidget in a comment"), 0);
}

TEST(Layering, DetectorFindsAViolationInAFile) {
  const fs::path dir = testOutputDirectory() / "layering_probe";
  fs::create_directories(dir / "src");
  std::ofstream(dir / "src" / "bad.cpp") << "#include <vector>\n#include <QString>\n";
  const auto found = violations(dir, kQt | kVtk | kZmq);
  fs::remove_all(dir);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(found[0].find("bad.cpp:2:"), std::string::npos);
}

TEST(Layering, CoreIncludesNoQtVtkOrZeroMq) {
  const fs::path core = fs::path(TANKSIDE_SOURCE_DIR) / "core";
  ASSERT_TRUE(fs::exists(core / "include"));
  const auto found = violations(core, kQt | kVtk | kZmq);
  EXPECT_TRUE(found.empty()) << joined(found);
}

TEST(Layering, NetIncludesNoQtOrVtk) {
  const fs::path net = fs::path(TANKSIDE_SOURCE_DIR) / "net";
  ASSERT_TRUE(fs::exists(net / "include"));
  const auto found = violations(net, kQt | kVtk);
  EXPECT_TRUE(found.empty()) << joined(found);
}

TEST(Layering, NetPublicHeadersExposeNoZeroMq) {
  const fs::path net_include = fs::path(TANKSIDE_SOURCE_DIR) / "net" / "include";
  const auto found = violations(net_include, kZmq);
  EXPECT_TRUE(found.empty()) << joined(found);
}

// The modules of core, each with the modules it may include (besides itself): model <
// params < camera < laser, vo, features < scanmatch < slam < pipeline; logging beside params,
// log (MCAP + rblog) beside the sensors, sim beside them (it renders what the sensors see),
// eval (metrics and accuracy studies over simulated data) above the sensors and sim; review
// (plot series, the report, bookmarks) above pipeline, and nothing below it may include it.
// core/cli, the command line, sits on top and may include everything.
const std::map<std::string, std::set<std::string>>& moduleOrder() {
  static const std::map<std::string, std::set<std::string>> order = {
      {"model", {}},
      {"params", {"model"}},
      {"logging", {"model", "params"}},
      {"camera", {"model", "params"}},
      {"laser", {"model", "params", "logging", "camera"}},
      {"vo", {"model", "params", "logging", "camera"}},
      {"features", {"model", "params", "logging"}},
      {"sim", {"model", "params", "logging", "camera"}},
      {"log", {"model", "params", "logging", "camera"}},
      {"scanmatch", {"model", "params", "logging", "features"}},
      {"slam", {"model", "params", "logging", "features", "scanmatch"}},
      {"eval", {"model", "params", "logging", "camera", "laser", "vo", "features", "sim", "scanmatch", "slam"}},
      {"pipeline", {"model", "params", "logging", "camera", "laser", "vo", "features", "sim", "log",
                    "scanmatch", "slam", "eval"}},
      {"review", {"model", "params", "logging", "camera", "laser", "vo", "features", "log", "scanmatch", "slam",
                  "eval", "pipeline"}},
  };
  return order;
}

// Calls `visit(number, line)` for each line of the file, numbered from 1.
void forEachLine(const fs::path& path, const std::function<void(int, const std::string&)>& visit) {
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) visit(++number, line);
}

struct ModuleInclude {
  std::string from_module;
  std::string to_module;
  std::string where;  // file:line: text
};

// Every `#include "tankside/core/<module>/..."` (and of net or gui) in the files of core's
// module folders (core/include/tankside/core/<m>, core/src/<m>).
std::vector<ModuleInclude> moduleIncludes(const fs::path& core_root) {
  static const std::regex include_re(R"(^\s*#\s*include\s*[<"]tankside/(core/([a-z_]+)|net|gui)/)");
  std::vector<ModuleInclude> found;
  for (const fs::path& base : {core_root / "include" / "tankside" / "core", core_root / "src"}) {
    if (!fs::exists(base)) continue;
    for (const auto& module_dir : fs::directory_iterator(base)) {
      if (!module_dir.is_directory()) continue;
      const std::string module = module_dir.path().filename().string();
      for (const auto& entry : fs::recursive_directory_iterator(module_dir.path())) {
        if (!entry.is_regular_file()) continue;
        forEachLine(entry.path(), [&](int number, const std::string& line) {
          std::smatch m;
          if (!std::regex_search(line, m, include_re)) return;
          const std::string to = m[2].matched ? m[2].str() : m[1].str();
          found.push_back({module, to, entry.path().string() + ":" + std::to_string(number) + ": " + line});
        });
      }
    }
  }
  return found;
}

std::vector<std::string> orderViolations(const std::vector<ModuleInclude>& includes) {
  std::vector<std::string> found;
  for (const ModuleInclude& inc : includes) {
    if (inc.to_module == inc.from_module) continue;
    const auto it = moduleOrder().find(inc.from_module);
    if (it == moduleOrder().end()) {
      found.push_back(inc.where + "  (module '" + inc.from_module + "' is not in the layering order)");
    } else if (!it->second.count(inc.to_module)) {
      found.push_back(inc.where + "  ('" + inc.from_module + "' may not include '" + inc.to_module + "')");
    }
  }
  return found;
}

// One cycle of the module graph the includes draw, as "a -> b -> a"; empty when there is none.
std::string findCycle(const std::vector<ModuleInclude>& includes) {
  std::map<std::string, std::set<std::string>> edges;
  for (const ModuleInclude& inc : includes) {
    if (inc.to_module != inc.from_module) edges[inc.from_module].insert(inc.to_module);
  }
  std::map<std::string, int> state;  // 0 unvisited, 1 on the path, 2 done
  std::vector<std::string> path;
  std::string cycle;
  std::function<bool(const std::string&)> visit = [&](const std::string& node) {
    state[node] = 1;
    path.push_back(node);
    for (const std::string& next : edges[node]) {
      if (state[next] == 1) {
        auto start = std::find(path.begin(), path.end(), next);
        for (auto p = start; p != path.end(); ++p) cycle += *p + " -> ";
        cycle += next;
        return true;
      }
      if (state[next] == 0 && visit(next)) return true;
    }
    path.pop_back();
    state[node] = 2;
    return false;
  };
  for (const auto& [node, targets] : edges) {
    if (state[node] == 0 && visit(node)) break;
  }
  return cycle;
}

TEST(Layering, ModuleOrderIsADirectedAcyclicGraph) {
  // The order itself must not allow a cycle, or the check below would let one through.
  std::vector<ModuleInclude> allowed;
  for (const auto& [from, targets] : moduleOrder()) {
    for (const std::string& to : targets) {
      EXPECT_TRUE(moduleOrder().count(to)) << from << " lists unknown module " << to;
      allowed.push_back({from, to, from + " -> " + to});
    }
  }
  EXPECT_EQ(findCycle(allowed), "");
}

TEST(Layering, DetectorFindsAnIncludeAgainstTheOrderAndACycle) {
  const fs::path dir = testOutputDirectory() / "module_order_probe";
  fs::remove_all(dir);
  fs::create_directories(dir / "src" / "slam");
  fs::create_directories(dir / "src" / "scanmatch");
  std::ofstream(dir / "src" / "slam" / "a.cpp") << "#include \"tankside/core/scanmatch/m.h\"\n";
  std::ofstream(dir / "src" / "scanmatch" / "m.cpp")
      << "#include <vector>\n#include \"tankside/core/slam/a.h\"\n";
  const auto includes = moduleIncludes(dir);
  fs::remove_all(dir);
  const auto found = orderViolations(includes);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(found[0].find("m.cpp:2:"), std::string::npos) << found[0];
  EXPECT_NE(found[0].find("'scanmatch' may not include 'slam'"), std::string::npos) << found[0];
  const std::string cycle = findCycle(includes);
  EXPECT_TRUE(cycle == "scanmatch -> slam -> scanmatch" || cycle == "slam -> scanmatch -> slam") << cycle;
}

TEST(Layering, CoreModulesIncludeOnlyTheModulesBelowThem) {
  const fs::path core = fs::path(TANKSIDE_SOURCE_DIR) / "core";
  const auto includes = moduleIncludes(core);
  ASSERT_GT(includes.size(), 100u);  // the scan saw the tree
  const auto found = orderViolations(includes);
  EXPECT_TRUE(found.empty()) << joined(found);
  EXPECT_EQ(findCycle(includes), "");
}

TEST(Layering, CoreModulesIncludeNothingOfTheCommandLine) {
  // The command line's own headers (core/cli/*.h) are included by name, without a path.
  const fs::path core = fs::path(TANKSIDE_SOURCE_DIR) / "core";
  std::set<std::string> cli_headers;
  for (const auto& entry : fs::directory_iterator(core / "cli")) {
    if (entry.path().extension() == ".h") cli_headers.insert(entry.path().filename().string());
  }
  ASSERT_FALSE(cli_headers.empty());
  static const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<std::string> found;
  for (const fs::path& base : {core / "include", core / "src"}) {
    for (const auto& entry : fs::recursive_directory_iterator(base)) {
      if (!entry.is_regular_file()) continue;
      forEachLine(entry.path(), [&](int number, const std::string& line) {
        std::smatch m;
        if (!std::regex_search(line, m, include_re)) return;
        const std::string header = m[1].str();
        const std::string base_name = header.substr(header.rfind('/') == std::string::npos ? 0 : header.rfind('/') + 1);
        if (cli_headers.count(base_name) && header.rfind("tankside/", 0) != 0) {
          found.push_back(entry.path().string() + ":" + std::to_string(number) + ": " + line);
        }
      });
    }
  }
  EXPECT_TRUE(found.empty()) << joined(found);
}

}  // namespace
