// `sloshdock stabilize` run as a user would run it: two MPC test episodes (files, table, the
// seeds' independence of --threads) and bad input refused with one-line messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "cli_test_support.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;
using ::testing::HasSubstr;

class StabilizeCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sloshdock::testing::FreshTestFolder("sloshdock_stabilize_");
    // The command exists only in builds with the RL layer (SLOSHDOCK_WITH_TORCH).
    if (Run("stabilize --help") != 0) GTEST_SKIP() << "sloshdock built without the RL layer";
  }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& arguments) { return sloshdock::testing::RunCli(dir_, arguments); }
  std::string Stderr() { return ReadFile(dir_ / "stderr"); }
  std::string Stdout() { return ReadFile(dir_ / "stdout"); }

  fs::path dir_;
};

TEST_F(StabilizeCommand, TwoMpcEpisodesWriteTheTablesAndDoNotDependOnThreads) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const fs::path out = dir_ / "run";
  ASSERT_EQ(Run("stabilize --controller mpc --episodes 2 --seed 1 --threads 2 --out " + out.string()), 0)
      << Stderr();
  for (const char* file : {"episodes.csv", "summary.json", "table.md", "resolved_config.yaml"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  // Two episodes with seeds 1 and 2, four pushes each.
  const std::string csv = ReadFile(out / "episodes.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_THAT(csv, HasSubstr("seed,stable_after_every_push,terminated,push1_time_s,push1_restabilise_s"));
  EXPECT_THAT(csv, HasSubstr("push4_restabilise_s"));
  EXPECT_THAT(csv, HasSubstr("\n1,"));
  EXPECT_THAT(csv, HasSubstr("\n2,"));
  // The MPC-only controller re-stabilises after every push in these episodes.
  const std::string summary = ReadFile(out / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"task\": \"planar_lab_mpc\""));
  EXPECT_THAT(summary, HasSubstr("\"fraction\": 1.0"));
  const std::string table = ReadFile(out / "table.md");
  EXPECT_THAT(table, HasSubstr("| mpc | 2 | 100.0 % (2/2) |"));
  EXPECT_THAT(table, HasSubstr("re-stabilise push 4 (s)"));
  EXPECT_THAT(Stdout(), HasSubstr("stable after every push"));
  // The Monte Carlo engine's progress line, and its state file for --resume.
  EXPECT_THAT(Stderr(), HasSubstr("stabilize ["));
  EXPECT_THAT(Stderr(), HasSubstr("] 2/2 episodes"));
  EXPECT_TRUE(std::filesystem::exists(out / "eval_state.txt"));
  // The resolved config is a valid task config in test mode.
  EXPECT_THAT(ReadFile(out / "resolved_config.yaml"), HasSubstr("mode: test"));

  // One thread gives the same episodes (the wall-time column aside), and the resolved config
  // reads back as --task-config.
  const fs::path again = dir_ / "again";
  ASSERT_EQ(Run("stabilize --controller mpc --episodes 2 --seed 1 --threads 1 --task-config " +
                (out / "resolved_config.yaml").string() + " --out " + again.string()), 0)
      << Stderr();
  const auto strip_wall = [](std::string text) {
    std::string result;
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      const std::string line = text.substr(start, end - start);
      result += line.substr(0, line.rfind(',')) + "\n";
      start = end + 1;
    }
    return result;
  };
  EXPECT_EQ(strip_wall(ReadFile(again / "episodes.csv")), strip_wall(csv));
}

TEST_F(StabilizeCommand, BadInputIsRefusedWithOneLine) {
  SLOSHDOCK_SKIP_WITHOUT_RL();
  const std::string out = " --out " + (dir_ / "bad").string();
  EXPECT_EQ(Run("stabilize --controller pid --episodes 1" + out), 2);
  EXPECT_THAT(Stderr(), HasSubstr("option '--controller' = 'pid' is not allowed: allowed mpc, policy"));
  EXPECT_EQ(Run("stabilize --controller mpc --episodes 0" + out), 2);
  EXPECT_THAT(Stderr(), HasSubstr("--episodes"));
  EXPECT_EQ(Run("stabilize --controller policy --episodes 1" + out), 2);
  EXPECT_THAT(Stderr(), HasSubstr("'--policy' is required"));
  // A policy of another task is refused in one line.
  const std::string pendulum =
      std::string(SLOSHDOCK_SOURCE_DIR) + "/models/pendulum/ppo_pendulum_seed1/policy.pt";
  if (fs::exists(pendulum)) {
    EXPECT_EQ(Run("stabilize --controller policy --policy " + pendulum + " --episodes 1" + out), 2);
    const std::string message = Stderr();
    EXPECT_THAT(message, HasSubstr("was trained on task 'pendulum'"));
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  }
  // A bad task config names the field.
  const fs::path config = dir_ / "task.yaml";
  std::ofstream(config) << "task:\n  pushes:\n    max_speed: -1\n";
  EXPECT_EQ(Run("stabilize --controller mpc --episodes 1 --task-config " + config.string() + out), 2);
  EXPECT_THAT(Stderr(), HasSubstr("task.pushes.max_speed"));
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "episodes.csv"));
}

}  // namespace
