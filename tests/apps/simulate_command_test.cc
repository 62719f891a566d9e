// `sloshdock simulate` run as a user would run it: outputs of a good config, and one-line messages
// naming field, value and allowed range for bad ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;

struct RunResult {
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
};

class SimulateCommand : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_cli_"); }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `yaml` to a config file and runs simulate on it.
  RunResult RunWithConfig(const std::string& yaml) {
    const fs::path config = dir_ / "config.yaml";
    std::ofstream(config) << yaml;
    return Run("simulate --config " + config.string() + " --out " + (dir_ / "out").string());
  }

  RunResult Run(const std::string& arguments) {
    RunResult result;
    result.exit_code = sloshdock::testing::RunCli(dir_, arguments);
    result.stdout_text = ReadFile(dir_ / "stdout");
    result.stderr_text = ReadFile(dir_ / "stderr");
    return result;
  }

  // A failed run prints exactly one line containing every expected fragment.
  void ExpectOneLineError(const RunResult& result, const std::vector<std::string>& fragments) {
    EXPECT_NE(result.exit_code, 0);
    EXPECT_EQ(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n'), 1)
        << result.stderr_text;
    for (const std::string& fragment : fragments) {
      EXPECT_THAT(result.stderr_text, ::testing::HasSubstr(fragment));
    }
    EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json"));
  }

  fs::path dir_;
};

TEST_F(SimulateCommand, DefaultDockingConfigWritesHistoryAndSummary) {
  const RunResult result = Run("simulate --config " + std::string(SLOSHDOCK_SOURCE_DIR) +
                               "/configs/docking_fill50.yaml --out " + (dir_ / "out").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_THAT(result.stdout_text, ::testing::HasSubstr("control effort"));
  const std::string csv = ReadFile(dir_ / "out" / "history.csv");
  // Header plus one row per control step (600 s at 1 s).
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 601);
  EXPECT_THAT(csv, ::testing::StartsWith("time,x_rsw,y_rsw,z_rsw"));
  const std::string summary = ReadFile(dir_ / "out" / "summary.json");
  EXPECT_THAT(summary, ::testing::HasSubstr("\"status\": \"completed\""));
  EXPECT_THAT(summary, ::testing::HasSubstr("\"slosh_mass_kg\""));
  // The resolved config is itself a valid config that reproduces the run.
  const fs::path resolved = dir_ / "out" / "resolved_config.yaml";
  ASSERT_TRUE(fs::exists(resolved));
  const RunResult again = Run("simulate --config " + resolved.string() + " --out " +
                              (dir_ / "again").string());
  EXPECT_EQ(again.exit_code, 0) << again.stderr_text;
}

TEST_F(SimulateCommand, AllShippedConfigsRun) {
  for (const std::string name : {"docking_fill10", "docking_fill30", "docking_fill70",
                                 "docking_fill90", "planar_platform"}) {
    const RunResult result = Run("simulate --config " + std::string(SLOSHDOCK_SOURCE_DIR) +
                                 "/configs/" + name + ".yaml --out " + (dir_ / name).string());
    EXPECT_EQ(result.exit_code, 0) << name << ": " << result.stderr_text;
    EXPECT_TRUE(fs::exists(dir_ / name / "history.csv")) << name;
  }
}

TEST_F(SimulateCommand, SameConfigGivesIdenticalHistory) {
  const std::string config = std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/planar_platform.yaml";
  ASSERT_EQ(Run("simulate --config " + config + " --out " + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(Run("simulate --config " + config + " --out " + (dir_ / "b").string()).exit_code, 0);
  EXPECT_EQ(ReadFile(dir_ / "a" / "history.csv"), ReadFile(dir_ / "b" / "history.csv"));
}

TEST_F(SimulateCommand, NegativeMassIsRejected) {
  ExpectOneLineError(RunWithConfig("tanker:\n  dry_mass: -250\n"),
                     {"tanker.dry_mass", "-250", "> 0"});
}

TEST_F(SimulateCommand, FillOutsideTheOpenUnitIntervalIsRejected) {
  ExpectOneLineError(RunWithConfig("tank:\n  fill: 1.5\n"), {"tank.fill", "1.5", "(0, 1)"});
  ExpectOneLineError(RunWithConfig("tank:\n  fill: 0\n"), {"tank.fill", "= 0", "(0, 1)"});
}

TEST_F(SimulateCommand, NanIsRejected) {
  ExpectOneLineError(RunWithConfig("tank:\n  radius: .nan\n"),
                     {"tank.radius", "nan", "finite"});
  ExpectOneLineError(RunWithConfig("initial_state:\n  velocity: [0, .nan, 0]\n"),
                     {"initial_state.velocity[1]", "nan"});
}

TEST_F(SimulateCommand, UnknownKeyIsRejected) {
  ExpectOneLineError(RunWithConfig("tank:\n  fil: 0.5\n"), {"unknown key", "tank.fil"});
  ExpectOneLineError(RunWithConfig("vehicle: planar\nplatform:\n  masss: 3\n"),
                     {"unknown key", "platform.masss"});
}

TEST_F(SimulateCommand, MissingFileIsRejected) {
  const RunResult result = Run("simulate --config /nonexistent/dock.yaml --out " +
                               (dir_ / "out").string());
  ExpectOneLineError(result, {"/nonexistent/dock.yaml", "cannot be opened"});
}

TEST_F(SimulateCommand, CorruptYamlAndBadChoicesAreRejected) {
  ExpectOneLineError(RunWithConfig("tank: [unclosed\n"), {"not valid YAML"});
  ExpectOneLineError(RunWithConfig("tank:\n  slosh_model: foam\n"),
                     {"tank.slosh_model", "foam", "coupled, rigid, frozen"});
  ExpectOneLineError(RunWithConfig("vehicle: rocket\n"), {"vehicle", "rocket", "tanker, planar"});
  ExpectOneLineError(RunWithConfig("commands:\n  - {start: 5, end: 2, action: [0,0,0,0,0,0]}\n"),
                     {"commands[0].end", "= 2", "> start"});
  ExpectOneLineError(RunWithConfig("commands:\n  - {start: 0, end: 2, action: [2,0,0,0,0,0]}\n"),
                     {"commands[0].action[0]", "= 2", "[-1, 1]"});
  ExpectOneLineError(RunWithConfig("vehicle: planar\nplatform:\n  mass: -1\n"),
                     {"platform.mass", "-1"});
}

TEST_F(SimulateCommand, HelpIsAvailableForEveryCommand) {
  const RunResult top = Run("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_THAT(top.stdout_text, ::testing::HasSubstr("simulate"));
  const RunResult simulate = Run("simulate --help");
  EXPECT_EQ(simulate.exit_code, 0);
  EXPECT_THAT(simulate.stdout_text, ::testing::HasSubstr("--config"));
}

}  // namespace
