// The dependency rule, checked on the sources: core includes no Qt, VTK or ZeroMQ header;
// net includes no Qt or VTK header. A violation names the file and line.

#include <filesystem>
#include <fstream>
#include <regex>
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

}  // namespace
