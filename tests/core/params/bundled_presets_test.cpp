#include "tankside/core/params/bundled_presets.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tankside/core/model/input_file.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/params/preset_file.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::core {
namespace {

namespace fs = std::filesystem;

const fs::path kShipped = fs::path(TANKSIDE_SOURCE_DIR) / "resources" / "presets";

TEST(BundledPresets, ABareNameIsFoundInTheFirstDirectoryThatHasIt) {
  const fs::path scratch = fs::temp_directory_path() / "tankside-bundled-presets";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  std::ofstream(scratch / "fastslam.yaml") << "slam:\n  filter: ekf\n";
  EXPECT_EQ(resolvePreset("fastslam", {scratch, kShipped}), scratch / "fastslam.yaml");
  EXPECT_EQ(resolvePreset("fastslam", {kShipped, scratch}), kShipped / "fastslam.yaml");
  EXPECT_EQ(resolvePreset("paper-method", {scratch, kShipped}), kShipped / "paper-method.yaml");
  const std::vector<std::string> names = bundledPresetNames({scratch, kShipped});
  EXPECT_EQ(names, (std::vector<std::string>{"fastslam", "paper-method", "small-cameras"}));
  fs::remove_all(scratch);
}

TEST(BundledPresets, AnExistingPathIsTakenAsItIs) {
  const fs::path file = kShipped / "fastslam.yaml";
  EXPECT_EQ(resolvePreset(file.string(), {}), file);
  // Something other than a file by that name is handed on, for the reader to refuse.
  EXPECT_EQ(resolvePreset(kShipped.string(), {kShipped}), kShipped);
}

TEST(BundledPresets, AnUnknownNameIsRefusedWithTheShippedOnes) {
  try {
    resolvePreset("paper-methd", {kShipped});
    FAIL() << "an unknown preset was resolved";
  } catch (const InputFileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "paper-methd: no such preset file or bundled preset (bundled presets: fastslam, "
              "paper-method, small-cameras)");
  }
  // A name with an extension or a directory is a path only: no bundled look-up.
  EXPECT_THROW(resolvePreset("fastslam.yaml", {kShipped}), InputFileError);
  EXPECT_THROW(resolvePreset("nowhere/fastslam", {kShipped}), InputFileError);
  try {
    resolvePreset("x", {fs::path("/nonexistent-tankside-dir")});
    FAIL();
  } catch (const InputFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bundled presets: none found"), std::string::npos) << e.what();
  }
}

// Every shipped preset loads into the full parameter set and changes what it says it does.
TEST(BundledPresets, EveryShippedPresetLoads) {
  for (const std::string& name : bundledPresetNames({kShipped})) {
    ParameterRegistry registry;
    defineCoreParameters(registry);
    EXPECT_GT(loadPresetFile(registry, resolvePreset(name, {kShipped})), 0u) << name;
  }
  ParameterRegistry registry;
  defineCoreParameters(registry);
  loadPresetFile(registry, resolvePreset("paper-method", {kShipped}));
  EXPECT_EQ(registry.text("laser.method"), "paper");
  EXPECT_EQ(registry.text("vo.method"), "paper");
  EXPECT_EQ(registry.text("slam.compass_use"), "control");
}

}  // namespace
}  // namespace tankside::core
