#include "tankside/core/params/preset_file.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "../../support/test_output.h"

namespace tankside::core {
namespace {
using tankside::testing::testOutputDirectory;


class PresetFile : public ::testing::Test {
 protected:
  void SetUp() override {
    r_.define(ParameterSpec::real("laser.baseline_m", 0.10, "m", 0.01, 1.0, "laser plane spacing"));
    r_.define(ParameterSpec::integer("laser.segments", 23, "", 1, 200, "image segments"));
    r_.define(ParameterSpec::flag("vo.subpixel", true, "sub-pixel peak"));
    r_.define(ParameterSpec::choice("slam.filter", "ekf", {"ekf", "fastslam"}, "filter"));
    r_.define(ParameterSpec::text("station.title", "Tank \"A\"", "window title"));
    r_.define(ParameterSpec::real("sim.camera.k1", -0.2, "", -1.0, 1.0, "radial distortion"));
  }

  std::string expectError(std::string_view text) {
    try {
      parsePreset(r_, text, "trial.yaml");
    } catch (const PresetError& e) {
      return e.what();
    }
    ADD_FAILURE() << "preset was accepted:\n" << text;
    return {};
  }

  ParameterRegistry r_;
};

TEST_F(PresetFile, NestedAndDottedKeysBothWork) {
  const auto values = parsePreset(r_,
                                  "laser:\n"
                                  "  segments: 31\n"
                                  "  baseline_m: 0.12\n"
                                  "slam.filter: fastslam\n"
                                  "sim:\n"
                                  "  camera.k1: 0.05\n",
                                  "p.yaml");
  r_.setAll(values);
  EXPECT_EQ(r_.integer("laser.segments"), 31);
  EXPECT_DOUBLE_EQ(r_.real("laser.baseline_m"), 0.12);
  EXPECT_EQ(r_.text("slam.filter"), "fastslam");
  EXPECT_DOUBLE_EQ(r_.real("sim.camera.k1"), 0.05);
}

TEST_F(PresetFile, UnknownKeyIsNamedWithItsLine) {
  const std::string message = expectError("laser:\n  segments: 31\n  treshold: 40\n");
  EXPECT_NE(message.find("trial.yaml:3:"), std::string::npos) << message;
  EXPECT_NE(message.find("laser.treshold"), std::string::npos) << message;
}

TEST_F(PresetFile, BadValuesAreNamedWithTheirLine) {
  EXPECT_NE(expectError("laser.segments: 0\n").find("trial.yaml:1: laser.segments"),
            std::string::npos);
  EXPECT_NE(expectError("\n\nvo.subpixel: perhaps\n").find("trial.yaml:3:"), std::string::npos);
  EXPECT_NE(expectError("laser.segments: [1, 2]\n").find("not a list"), std::string::npos);
  EXPECT_NE(expectError("laser.segments:\n").find("no value"), std::string::npos);
  EXPECT_NE(expectError("laser.segments: 5\nlaser:\n  segments: 6\n").find("trial.yaml:3:"),
            std::string::npos);
  EXPECT_NE(expectError("- a\n- b\n").find("mapping"), std::string::npos);
}

TEST_F(PresetFile, SyntaxErrorsCarryTheLine) {
  const std::string message = expectError("laser:\n  segments: 31\n bad: [unclosed\n");
  EXPECT_NE(message.find("trial.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("YAML"), std::string::npos) << message;
}

TEST_F(PresetFile, FailedLoadAppliesNothing) {
  const auto path = testOutputDirectory() / "preset_partial.yaml";
  std::ofstream(path) << "laser.segments: 40\nlaser.baseline_m: 7\n";
  EXPECT_THROW(loadPresetFile(r_, path), PresetError);
  EXPECT_EQ(r_.integer("laser.segments"), 23);
  std::filesystem::remove(path);
}

TEST_F(PresetFile, MissingFileIsReportedByPath) {
  try {
    loadPresetFile(r_, "/nonexistent/dir/p.yaml");
    FAIL();
  } catch (const PresetError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/p.yaml"), std::string::npos);
  }
}

TEST_F(PresetFile, SaveThenLoadRoundTripsEveryValue) {
  r_.setAll({{"laser.segments", std::int64_t{17}},
             {"laser.baseline_m", 0.30000000000000004},
             {"vo.subpixel", false},
             {"slam.filter", std::string("fastslam")},
             {"station.title", std::string("Pool # 2 \"deep\" \\ end")},
             {"sim.camera.k1", -0.125}});
  const auto before = r_.values();
  const auto path = testOutputDirectory() / "preset_roundtrip.yaml";
  savePresetFile(r_, path);
  r_.resetToDefaults();
  ASSERT_NE(r_.values(), before);
  EXPECT_EQ(loadPresetFile(r_, path), before.size());
  EXPECT_EQ(r_.values(), before);
  std::filesystem::remove(path);
}

TEST_F(PresetFile, ChangedOnlyLeavesDefaultsOut) {
  r_.set("laser.segments", std::int64_t{40});
  const std::string text = formatPreset(r_, true);
  EXPECT_NE(text.find("segments: 40"), std::string::npos) << text;
  EXPECT_EQ(text.find("baseline_m"), std::string::npos) << text;
  EXPECT_EQ(text.find("slam"), std::string::npos) << text;
}

TEST_F(PresetFile, EmptyPresetSetsNothing) {
  EXPECT_TRUE(parsePreset(r_, "# only a comment\n", "c.yaml").empty());
}

// Hostile presets: each is refused with its line and a reason, never walked without end.
TEST_F(PresetFile, AnAliasThatContainsItselfIsRefused) {
  const std::string m = expectError("a: &a\n  b: *a\n");
  EXPECT_NE(m.find("trial.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("nested deeper than 8 levels"), std::string::npos) << m;
  // The same through a longer cycle and under a group that exists.
  EXPECT_NE(expectError("laser: &l\n  x: &x\n    y: *l\n").find("deeper"), std::string::npos);
}

TEST_F(PresetFile, AliasesThatMultiplyTheWalkAreCut) {
  // Each level refers to the previous one ten times: 10^6 entries from seven lines.
  std::string text = "l0: &l0 {}\n";  // empty mappings: no name to refuse on the way
  for (int i = 1; i <= 6; ++i) {
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " {";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + std::string("k") + std::to_string(k) + ": *l" + std::to_string(i - 1);
    text += "}\n";
  }
  const std::string m = expectError(text);
  EXPECT_NE(m.find("more than 10000 entries"), std::string::npos) << m;
}

TEST_F(PresetFile, ASecondDocumentIsRefused) {
  const std::string m = expectError("laser.segments: 5\n---\nlaser.segments: 9\n");
  EXPECT_NE(m.find("trial.yaml:2: a second YAML document"), std::string::npos) << m;  // the "---"
}

// Found by preset_fuzz: a ',' that no list or mapping holds made yaml-cpp's LoadAll start one
// empty document after another at the same place, for ever and with growing memory.
TEST_F(PresetFile, AStrayCommaIsASyntaxErrorNotAHang) {
  for (const std::string& text : {std::string(","), std::string("  ,\n"), std::string("# c\n, b\n"),
                                 std::string("# about the parser\n, dotted keys\nlaser:\n  segments: 4\n"),
                                 std::string("!!binary ,")}) {
    const std::string m = expectError(text);
    EXPECT_NE(m.find("YAML syntax: a token that cannot start a value"), std::string::npos) << m;
    EXPECT_LT(m.size(), 200u) << m;
  }
  const std::string m = expectError("# c\n, b\n");
  EXPECT_EQ(m.rfind("trial.yaml:2: ", 0), 0u) << m;
  // An alias of an anchor left behind by the same stuck document is refused too.
  EXPECT_NE(expectError("&a *a").find("YAML syntax: the referenced anchor is not defined"), std::string::npos);
  // Two whole documents are still counted as such.
  const std::string two = expectError("laser.segments: 5\n---\nlaser.segments: 6\n");
  EXPECT_NE(two.find("trial.yaml:2: a second YAML document ('---'): a preset is one document, 2 found"),
            std::string::npos) << two;
}

TEST_F(PresetFile, ADirectoryOrAFifoIsNoPreset) {
  const auto dir = testOutputDirectory() / "preset_dir.yaml";
  std::filesystem::create_directories(dir);
  try {
    loadPresetFile(r_, dir);
    ADD_FAILURE() << "a directory was taken as a preset";
  } catch (const PresetError& e) {
    // The file as a whole is refused: its path and the reason, no line number.
    EXPECT_EQ(std::string(e.what()), dir.string() + ": preset must be a regular file, this is a directory");
  }
  EXPECT_THROW(loadPresetFile(r_, "/dev/zero"), PresetError);
}

TEST_F(PresetFile, AHugeTokenIsCutInTheReason) {
  const std::string m = expectError("laser.segments: " + std::string(10'000'000, '7') + "x\n");
  EXPECT_LT(m.size(), 200u + std::string("trial.yaml:1: ").size());
  EXPECT_NE(m.find("chars)"), std::string::npos) << m;
  const std::string key = expectError(std::string(5'000'000, 'k') + ": 1\n");
  EXPECT_LT(key.size(), 220u) << key.substr(0, 300);
}

TEST_F(PresetFile, SaveRefusesToOverwriteAPresetItRead) {
  const auto path = testOutputDirectory() / "preset_input.yaml";
  savePresetFile(r_, path);
  const auto before = std::filesystem::file_size(path);
  EXPECT_THROW(savePresetFile(r_, path, true, {path}), PresetError);
  EXPECT_EQ(std::filesystem::file_size(path), before);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace tankside::core
