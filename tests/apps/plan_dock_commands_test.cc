// `sloshdock plan` and `sloshdock dock` run as a user would run them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;

// The rows of an episodes.csv without its two timing columns (found by name in the header).
std::string WithoutTimings(const std::string& csv) {
  std::stringstream in(csv);
  std::string line, cell, kept;
  std::getline(in, line);
  std::vector<bool> timing;
  std::stringstream header(line);
  while (std::getline(header, cell, ',')) timing.push_back(cell == "mean_qp_ms" || cell == "wall_time_s");
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (std::size_t column = 0; std::getline(row, cell, ','); ++column) {
      if (column >= timing.size() || !timing[column]) kept += cell + ",";
    }
    kept += "\n";
  }
  return kept;
}

class PlanDockCommands : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_plan_"); }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& arguments) { return sloshdock::testing::RunCli(dir_, arguments); }
  std::string Stderr() { return ReadFile(dir_ / "stderr"); }
  std::string Config() { return std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/mpc_docking.yaml"; }

  // The shipped config with `replace` substituted for `find`.
  std::string ConfigWith(const std::string& find, const std::string& replace) {
    std::string text = ReadFile(Config());
    const std::size_t at = text.find(find);
    EXPECT_NE(at, std::string::npos) << find;
    text.replace(at, find.size(), replace);
    const fs::path path = dir_ / "config.yaml";
    std::ofstream(path) << text;
    return path.string();
  }

  fs::path dir_;
};

TEST_F(PlanDockCommands, PlanWritesTrajectoryAndSolverSummary) {
  ASSERT_EQ(Run("plan --config " + Config() + " --out " + (dir_ / "plan").string()), 0) << Stderr();
  const std::string csv = ReadFile(dir_ / "plan" / "plan.csv");
  // Header + N + 1 stages: the default guidance's first plan is its transfer (60 stages).
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 62);
  const std::string summary = ReadFile(dir_ / "plan" / "summary.json");
  EXPECT_THAT(summary, ::testing::HasSubstr("\"status\": \"solved\""));
  EXPECT_THAT(summary, ::testing::HasSubstr("\"iterations\""));
  EXPECT_THAT(summary, ::testing::HasSubstr("\"solve_time_s\""));
}

TEST_F(PlanDockCommands, PlanFromOutsideTheZoneRecoversAndSaysSo) {
  const std::string config = ConfigWith("position: [30.0, -80.0, 5.0]", "position: [30.0, -80.0, 14.0]");
  ASSERT_EQ(Run("plan --config " + config + " --out " + (dir_ / "plan").string()), 0) << Stderr();
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("violates the scenario constraints (zone 4 m"));
  const std::string summary = ReadFile(dir_ / "plan" / "summary.json");
  EXPECT_THAT(summary, ::testing::HasSubstr("\"zone_m\": 4.0"));
}

TEST_F(PlanDockCommands, BadMpcSettingsAreRejected) {
  EXPECT_EQ(Run("plan --config " + ConfigWith("max_force: 10 ", "max_force: -3 ") + " --out " +
                (dir_ / "p").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("field 'mpc.max_force' = -3 is out of range: allowed > 0"));
  EXPECT_EQ(Run("plan --config " + ConfigWith("replan_period: 2.0", "replan_period: 3.0") + " --out " +
                (dir_ / "p").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("mpc.replan_period"));
  EXPECT_EQ(Run("plan --config " + ConfigWith("zone_max: [60, 100, 10]", "zone_max: [-70, 100, 10]") +
                " --out " + (dir_ / "p").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("scenario.zone_max[0]"));
  EXPECT_EQ(Run("plan --config " + ConfigWith("position: [30.0, -80.0, 5.0]", "position: [30.0, .nan, 5.0]") +
                " --out " + (dir_ / "p").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("initial_state.position[1]"));
}

TEST_F(PlanDockCommands, DockOneEpisodeWritesMetricsAndHistory) {
  ASSERT_EQ(Run("dock --controller mpc --config " + Config() + " --fill 0.3 --seed 5 --out " +
                (dir_ / "dock").string()), 0) << Stderr();
  const std::string episodes = ReadFile(dir_ / "dock" / "episodes.csv");
  // fill, seed, outcome, success, docked precisely, contact, no violation
  EXPECT_THAT(episodes, ::testing::HasSubstr("\n0.3,5,docked,1,1,1,0,"));
  EXPECT_TRUE(fs::exists(dir_ / "dock" / "history.csv"));
  // The resolved config is the one flown: the --fill, not the config's 0.5 (`cfd replay` reads it).
  EXPECT_THAT(ReadFile(dir_ / "dock" / "resolved_config.yaml"), ::testing::ContainsRegex("\n  fill: 0\\.(3|29999+)\n"));
  EXPECT_THAT(ReadFile(dir_ / "dock" / "summary.json"), ::testing::HasSubstr("\"success_ratio\": 1.0"));
  // Same seed, same result, whatever the thread count.
  ASSERT_EQ(Run("dock --config " + Config() + " --fill 0.3 --seed 5 --threads 1 --out " +
                (dir_ / "again").string()), 0);
  EXPECT_EQ(WithoutTimings(ReadFile(dir_ / "again" / "episodes.csv")), WithoutTimings(episodes));
}

TEST_F(PlanDockCommands, DockRejectsBadOptions) {
  EXPECT_EQ(Run("dock --controller ppo --out " + (dir_ / "d").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("'--controller' = 'ppo'"));
  EXPECT_EQ(Run("dock --config " + Config() + " --fill 1.4 --out " + (dir_ / "d").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("'--fill' = 1.4 is out of range: allowed (0, 1)"));
  EXPECT_EQ(Run("dock --config " + Config() + " --fill abc --out " + (dir_ / "d").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("'--fill' = 'abc'"));
  EXPECT_EQ(Run("dock --config /no/such.yaml --out " + (dir_ / "d").string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("cannot be opened"));
}

TEST_F(PlanDockCommands, DockAndPlanWorkFromAnyFolderWithTheBuiltInConfig) {
  // Run from a folder without configs/: the built-in copy of configs/mpc_docking.yaml is used.
  const fs::path elsewhere = dir_ / "elsewhere";
  fs::create_directories(elsewhere);
  const std::string cd = "cd " + elsewhere.string() + " && ";
  ASSERT_EQ(std::system((cd + SLOSHDOCK_CLI_PATH + " dock --fill 0.3 --seed 5 --out built_in > " +
                         (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string()).c_str()),
            0)
      << Stderr();
  ASSERT_EQ(std::system((cd + SLOSHDOCK_CLI_PATH + " plan --out plan > /dev/null 2>&1").c_str()), 0);
  EXPECT_TRUE(fs::exists(elsewhere / "plan" / "plan.csv"));
  EXPECT_THAT(ReadFile(elsewhere / "built_in" / "summary.json"),
              ::testing::HasSubstr("\"config\": \"built-in configs/mpc_docking.yaml\""));
  // The built-in copy is the shipped file: the same episode, every column but the timings.
  ASSERT_EQ(Run("dock --config " + Config() + " --fill 0.3 --seed 5 --out " +
                (dir_ / "file").string()), 0) << Stderr();
  EXPECT_EQ(WithoutTimings(ReadFile(elsewhere / "built_in" / "episodes.csv")),
            WithoutTimings(ReadFile(dir_ / "file" / "episodes.csv")));
}

TEST_F(PlanDockCommands, AFailedDockEpisodeNamesItsSeedAndResumeFliesTheRest) {
  // The history of seed 7 cannot be written (a folder stands at its path): the job stops with one
  // line naming that episode, keeps the episodes flown, and --resume flies only the others.
  const fs::path out = dir_ / "failing";
  fs::create_directories(out / "history_fill30_seed7.csv");
  EXPECT_EQ(Run("dock --config " + Config() + " --fill 0.3 --seed 5 --episodes 4 --threads 1 --history --out " +
                out.string()), 2);
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("sloshdock: error: episode at fill 30 %, seed 7: "));
  fs::remove_all(out / "history_fill30_seed7.csv");
  ASSERT_EQ(Run("dock --config " + Config() + " --fill 0.3 --seed 5 --episodes 4 --threads 1 --history --resume --out " +
                out.string()), 0) << Stderr();
  EXPECT_THAT(Stderr(), ::testing::HasSubstr("resuming: 2 of 4 episodes already flown"));
  for (int seed = 5; seed < 9; ++seed) {
    EXPECT_TRUE(fs::exists(out / ("history_fill30_seed" + std::to_string(seed) + ".csv"))) << seed;
  }
  // The same rows as an uninterrupted run.
  ASSERT_EQ(Run("dock --config " + Config() + " --fill 0.3 --seed 5 --episodes 4 --out " + (dir_ / "whole").string()), 0)
      << Stderr();
  EXPECT_EQ(WithoutTimings(ReadFile(out / "episodes.csv")), WithoutTimings(ReadFile(dir_ / "whole" / "episodes.csv")));
}

}  // namespace
