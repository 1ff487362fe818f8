#include "cli_app.h"
#include "command_line.h"
#include "subcommands.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "../support/test_output.h"
#include <nlohmann/json.hpp>

#include "tankside/core/version.h"

namespace tankside::cli {
namespace {
using tankside::testing::testOutputDirectory;


struct Result {
  int code;
  std::string out;
  std::string err;
};

Result run(std::vector<std::string> args) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = runCli(args, out, err);
  return {code, out.str(), err.str()};
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const Result r = run({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, std::string("tankside-cli ") + core::kVersion + "\n");
}

// The subcommands that formats.md and the README name: outside tools call them.
const std::vector<std::string> kDocumentedSubcommands = {
    "params", "info", "export", "recover", "sim", "calibrate", "laser", "laser-study",
    "eval", "slam", "vo", "vo-scale", "deadreckon"};

bool listsCommand(const std::string& help, const std::string& name) {
  // A listed command starts its own line, indented, followed by its summary.
  return help.find("\n  " + name + " ") != std::string::npos;
}

TEST(Cli, HelpListsEverySubcommand) {
  const Result r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Exit status"), std::string::npos);
  for (const std::string& name : kDocumentedSubcommands) {
    EXPECT_TRUE(listsCommand(r.out, name)) << name << " missing from:\n" << r.out;
  }
  for (const Subcommand& c : subcommands()) {
    EXPECT_TRUE(listsCommand(r.out, c.name)) << c.name << " missing from:\n" << r.out;
  }
  EXPECT_FALSE(listsCommand(r.out, "frobnicate"));
}

TEST(Cli, EverySubcommandAnswersHelp) {
  ASSERT_GE(subcommands().size(), kDocumentedSubcommands.size());
  for (const Subcommand& c : subcommands()) {
    const Result r = run({c.name, "--help"});
    EXPECT_EQ(r.code, 0) << c.name << ": " << r.err;
    EXPECT_NE(r.out.find(c.name), std::string::npos) << c.name << " --help does not name itself:\n" << r.out;
    EXPECT_TRUE(r.err.empty()) << c.name << ": " << r.err;
  }
}

TEST(Cli, NoArgumentsAndUnknownCommandsAreUsageErrors) {
  EXPECT_EQ(run({}).code, 2);
  const Result r = run({"frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos);
  EXPECT_TRUE(r.out.empty());
}

TEST(CliParams, PrintsEveryParameterAsJson) {
  const Result r = run({"params", "--set", "log.level=debug"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& p : json.at("parameters")) {
    if (p.at("name") == "log.level") {
      found = true;
      EXPECT_EQ(p.at("value"), "debug");
      EXPECT_EQ(p.at("default"), "info");
      EXPECT_EQ(p.at("type"), "choice");
    }
  }
  EXPECT_TRUE(found);
}

TEST(CliParams, BadValueIsBadInputWithAReason) {
  const Result r = run({"params", "--set", "log.level=loud"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("log.level"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one-line reason";
}

TEST(CliParams, BadPresetNamesFileAndLine) {
  const auto path = testOutputDirectory() / "cli_bad.yaml";
  std::ofstream(path) << "log:\n  level: debug\n  colour: red\n";
  const Result r = run({"params", "--params", path.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(path.string() + ":3:"), std::string::npos) << r.err;
  std::filesystem::remove(path);
}

TEST(CliParams, SaveWritesALoadablePreset) {
  const auto path = testOutputDirectory() / "cli_saved.yaml";
  ASSERT_EQ(run({"params", "--set", "log.level=error", "--save", path.string()}).code, 0);
  const Result r = run({"params", "--params", path.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"value\":\"error\""), std::string::npos);
  std::filesystem::remove(path);
}

TEST(CliParams, UsageErrors) {
  EXPECT_EQ(run({"params", "--unknown"}).code, 2);
  EXPECT_EQ(run({"params", "extra"}).code, 2);
  EXPECT_EQ(run({"params", "--set"}).code, 2);
  EXPECT_EQ(run({"params", "--help"}).code, 0);
}

TEST(CommandLine, ParsesOptionsFlagsAndRepeats) {
  CommandLine cl("laser", {{"--calib", true, false}, {"--set", true, true}, {"--fast", false, false}});
  cl.parse({"img.png", "--calib=c.yaml", "--set", "a=1", "--set", "b=2", "--fast", "-3"});
  EXPECT_EQ(cl.positionals(), (std::vector<std::string>{"img.png", "-3"}));
  EXPECT_EQ(cl.value("--calib"), "c.yaml");
  EXPECT_EQ(cl.values("--set"), (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_TRUE(cl.has("--fast"));
  CommandLine twice("laser", {{"--calib", true, false}});
  EXPECT_THROW(twice.parse({"--calib", "a", "--calib", "b"}), UsageError);
  CommandLine flag("laser", {{"--fast", false, false}});
  EXPECT_THROW(flag.parse({"--fast=yes"}), UsageError);
}

}  // namespace
}  // namespace tankside::cli
