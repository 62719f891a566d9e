// `sloshdock train` and `sloshdock eval-policy` run as a user would run them: one-line errors
// (exit status 2) for bad input, the config field docs in --help, --print-config, and short
// PPO and SAC runs whose exported policies are evaluated.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <regex>

#include "cli_test_support.h"
#include "sloshdock/rl/algorithms/ppo_args.h"
#include "sloshdock/rl/algorithms/sac_args.h"

namespace {

namespace fs = std::filesystem;
using sloshdock::testing::ReadFile;
using ::testing::HasSubstr;

// Names and docs of every Args field (read from the structs' VisitFields, header-only).
class DocCollector {
 public:
  template <class T>
  void Int(const char* name, T*, double, double, const char* doc) { Add(name, doc); }
  void Real(const char* name, double*, double, double, const char* doc) { Add(name, doc); }
  void Bool(const char* name, bool*, const char* doc) { Add(name, doc); }
  void Choice(const char* name, std::string*, const std::vector<std::string>&, const char* doc) {
    Add(name, doc);
  }
  void IntList(const char* name, std::vector<int>*, double, double, const char* doc) {
    Add(name, doc);
  }
  std::vector<std::pair<std::string, std::string>> fields;

 private:
  void Add(const char* name, const char* doc) { fields.emplace_back(name, doc); }
};

class TrainCommand : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = sloshdock::testing::FreshTestFolder("sloshdock_train_"); }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& arguments) { return sloshdock::testing::RunCli(dir_, arguments); }
  std::string Stdout() { return ReadFile(dir_ / "stdout"); }
  std::string Stderr() { return ReadFile(dir_ / "stderr"); }
  std::string Out(const std::string& name) { return (dir_ / name).string(); }

  std::string WriteConfig(const std::string& name, const std::string& yaml) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << yaml;
    return path.string();
  }

  // Exit status 2 and exactly one line on stderr containing every fragment.
  void ExpectOneLineError(const std::string& arguments, const std::vector<std::string>& fragments) {
    SCOPED_TRACE(arguments);
    EXPECT_EQ(Run(arguments), 2) << Stderr();
    const std::string text = Stderr();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_THAT(text, HasSubstr("sloshdock: error: "));
    for (const std::string& fragment : fragments) EXPECT_THAT(text, HasSubstr(fragment));
  }

  // The mean of eval-policy's line "mean return X +- Y over N episodes (min A, max B)".
  double PrintedMeanReturn() {
    const std::string text = Stdout();
    std::smatch match;
    if (!std::regex_search(text, match, std::regex("mean return (\\S+) \\+- (\\S+) over (\\d+) episodes"))) {
      ADD_FAILURE() << "no mean return line in: " << text;
      return std::nan("");
    }
    return std::strtod(match[1].str().c_str(), nullptr);
  }

  void ExpectRunFolder(const fs::path& run) {
    for (const char* file : {"progress.csv", "resolved_config.yaml", "checkpoint.pt", "policy.pt",
                             "summary.json"}) {
      EXPECT_TRUE(fs::exists(run / file)) << run / file;
    }
  }

  fs::path dir_;
};

TEST_F(TrainCommand, UnknownAlgorithmOrTaskIsNamed) {
  ExpectOneLineError("train --task pendulum --algo dqn --out " + Out("run"),
                     {"'--algo' = 'dqn'", "ppo, sac"});
  ExpectOneLineError("train --task cartpole --algo ppo --out " + Out("run"), {"cartpole"});
  ExpectOneLineError("train --task cartpole --algo sac --print-config", {"cartpole"});
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(TrainCommand, BadConfigFilesAreRejected) {
  const std::string unknown = WriteConfig("unknown.yaml", "num_envs: 2\nnum_env: 3\n");
  ExpectOneLineError("train --task pendulum --algo ppo --config " + unknown + " --out " + Out("run"),
                     {"unknown key 'num_env'", unknown});
  const std::string out_of_range = WriteConfig("range.yaml", "gamma: 2\n");
  ExpectOneLineError("train --task pendulum --algo ppo --config " + out_of_range + " --out " + Out("run"),
                     {"field 'gamma' = 2 is out of range: allowed [0, 1]"});
  // A SAC key in a PPO run is unknown.
  const std::string sac_key = WriteConfig("sac_key.yaml", "tau: 0.01\n");
  ExpectOneLineError("train --task pendulum --algo ppo --config " + sac_key + " --out " + Out("run"),
                     {"unknown key 'tau'"});
  const std::string not_whole = WriteConfig("whole.yaml", "learning_starts: 10.5\n");
  ExpectOneLineError("train --task pendulum --algo sac --config " + not_whole + " --out " + Out("run"),
                     {"field 'learning_starts' = 10.5 must be a whole number"});
  ExpectOneLineError("train --task pendulum --algo sac --config " + Out("missing.yaml"),
                     {"missing.yaml", "cannot be opened"});
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(TrainCommand, BadOverridesNameTheOption) {
  ExpectOneLineError("train --task pendulum --algo ppo --steps 0 --out " + Out("run"),
                     {"'--steps'", "field 'total_steps' = 0 is out of range: allowed [1, 1e+12]"});
  ExpectOneLineError("train --task pendulum --algo sac --threads 0 --out " + Out("run"),
                     {"'--threads'", "field 'num_threads' = 0 is out of range"});
  ExpectOneLineError("train --task pendulum --algo sac --seed -4 --out " + Out("run"),
                     {"'--seed'", "field 'seed' = -4 is out of range"});
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(TrainCommand, HelpListsEveryConfigFieldWithItsDoc) {
  ASSERT_EQ(Run("train --help"), 0) << Stderr();
  const std::string help = Stdout();
  EXPECT_THAT(help, HasSubstr("PPO config fields (YAML keys):"));
  EXPECT_THAT(help, HasSubstr("SAC config fields (YAML keys):"));
  EXPECT_THAT(help, HasSubstr("target_kl"));
  EXPECT_THAT(help, HasSubstr("stop the epochs when the approximate KL of a minibatch exceeds it"));
  EXPECT_THAT(help, HasSubstr("tau"));
  EXPECT_THAT(help, HasSubstr("Polyak factor of the target critics (eq. 14)"));
  DocCollector docs;
  sloshdock::rl::PpoArgs ppo;
  ppo.VisitFields(docs);
  sloshdock::rl::SacArgs sac;
  sac.VisitFields(docs);
  for (const auto& [name, doc] : docs.fields) {
    EXPECT_THAT(help, HasSubstr("  " + name + " ")) << name;
    EXPECT_THAT(help, HasSubstr(doc)) << name;
  }
}

TEST_F(TrainCommand, PrintConfigShowsTheResolvedArgsAndLoadsBack) {
  const std::string config = WriteConfig("sac.yaml", "batch_size: 64\nactor_hidden: [32, 16]\n");
  ASSERT_EQ(Run("train --task pendulum --algo sac --config " + config +
                " --steps 500 --seed 7 --threads 2 --print-config --out " + Out("run")), 0)
      << Stderr();
  const std::string printed = Stdout();
  EXPECT_THAT(printed, HasSubstr("\nseed: 7  #"));
  EXPECT_THAT(printed, HasSubstr("\ntotal_steps: 500  #"));
  EXPECT_THAT(printed, HasSubstr("\nnum_threads: 2  #"));
  EXPECT_THAT(printed, HasSubstr("\nbatch_size: 64  #"));
  EXPECT_THAT(printed, HasSubstr("\nactor_hidden: [32, 16]  #"));
  EXPECT_THAT(printed, HasSubstr("\ntau: 0.005  #"));
  EXPECT_FALSE(fs::exists(dir_ / "run"));  // nothing trained, nothing written
  // The printed file is a config: loaded without overrides it resolves to the same text.
  const std::string reloaded = WriteConfig("printed.yaml", printed);
  ASSERT_EQ(Run("train --task pendulum --algo sac --config " + reloaded + " --print-config"), 0)
      << Stderr();
  EXPECT_EQ(Stdout(), printed);
  // The paper file resolves to the defaults.
  ASSERT_EQ(Run("train --task pendulum --algo ppo --print-config"), 0) << Stderr();
  const std::string defaults = Stdout();
  ASSERT_EQ(Run("train --task pendulum --algo ppo --config " + std::string(SLOSHDOCK_SOURCE_DIR) +
                "/configs/rl/ppo_paper.yaml --print-config"), 0) << Stderr();
  EXPECT_EQ(Stdout(), defaults);
}

TEST_F(TrainCommand, EvalPolicyRejectsBadFilesAndOptions) {
  ExpectOneLineError("eval-policy --task pendulum --policy " + Out("no_such_policy.pt"),
                     {"no_such_policy.pt"});
  const fs::path garbage = dir_ / "garbage.pt";
  {
    std::ofstream out(garbage, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>((i * 7919 + 13) % 256));
  }
  ExpectOneLineError("eval-policy --task pendulum --policy " + garbage.string(), {"garbage.pt"});
  ExpectOneLineError("eval-policy --task pendulum --episodes 0 --policy " + garbage.string(),
                     {"'--episodes' = 0 is out of range"});
}

// A short PPO run (the acceptance smoke test), then its policy evaluated, truncated and used on
// the wrong task.
TEST_F(TrainCommand, PpoSmokeRunAndEvalPolicy) {
  const std::string config = WriteConfig(
      "ppo.yaml",
      "num_envs: 2\nrollout_steps: 256\nactor_hidden: [32, 32]\ncritic_hidden: [32, 32]\n"
      "final_eval_episodes: 2\n");
  const fs::path run = dir_ / "ppo_run";
  ASSERT_EQ(Run("train --task pendulum --algo ppo --config " + config + " --steps 2048 --quiet --out " +
                run.string()), 0) << Stderr();
  ExpectRunFolder(run);
  EXPECT_THAT(Stdout(), HasSubstr("2048 steps"));
  EXPECT_THAT(Stdout(), HasSubstr("over 2 episodes"));
  EXPECT_THAT(Stdout(), HasSubstr((run / "policy.pt").string()));
  // The run's resolved config is a config that reproduces its args.
  ASSERT_EQ(Run("train --task pendulum --algo ppo --config " + (run / "resolved_config.yaml").string() +
                " --print-config"), 0) << Stderr();
  EXPECT_THAT(Stdout(), HasSubstr("\nnum_envs: 2  #"));
  EXPECT_THAT(Stdout(), HasSubstr("\ntotal_steps: 2048  #"));
  EXPECT_THAT(Stdout(), HasSubstr("\ncritic_hidden: [32, 32]  #"));

  // Evaluation of the exported policy, with files.
  const std::string policy = (run / "policy.pt").string();
  ASSERT_EQ(Run("eval-policy --task pendulum --policy " + policy + " --episodes 3 --out " +
                Out("eval")), 0) << Stderr();
  EXPECT_TRUE(std::isfinite(PrintedMeanReturn())) << Stdout();
  EXPECT_THAT(Stdout(), HasSubstr("over 3 episodes"));
  const std::string csv = ReadFile(dir_ / "eval" / "returns.csv");
  EXPECT_EQ(csv.rfind("episode,seed,return,length\n", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
  EXPECT_THAT(ReadFile(dir_ / "eval" / "summary.json"), HasSubstr("\"return_mean\""));
  // Same seed, same returns.
  const std::string first = Stdout();
  ASSERT_EQ(Run("eval-policy --task pendulum --policy " + policy + " --episodes 3"), 0) << Stderr();
  EXPECT_EQ(Stdout().substr(0, Stdout().find('\n')), first.substr(0, first.find('\n')));

  // A truncated copy is rejected with a one-line message.
  const fs::path truncated = dir_ / "truncated.pt";
  fs::copy_file(policy, truncated);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  ExpectOneLineError("eval-policy --task pendulum --policy " + truncated.string(), {"truncated.pt"});

  // A pendulum policy on another task.
  ExpectOneLineError("eval-policy --task docking --policy " + policy, {"pendulum", "docking"});
}

TEST_F(TrainCommand, SacSmokeRunAndEvalPolicy) {
  const std::string config = WriteConfig(
      "sac.yaml",
      "learning_starts: 100\nbuffer_size: 10000\nactor_hidden: [32, 32]\ncritic_hidden: [32, 32]\n"
      "final_eval_episodes: 2\n");
  const fs::path run = dir_ / "sac_run";
  ASSERT_EQ(Run("train --task pendulum --algo sac --config " + config + " --steps 400 --quiet --out " +
                run.string()), 0) << Stderr();
  ExpectRunFolder(run);
  EXPECT_THAT(Stdout(), HasSubstr("400 steps"));
  ASSERT_EQ(Run("eval-policy --task pendulum --policy " + (run / "policy.pt").string() +
                " --episodes 3"), 0) << Stderr();
  EXPECT_TRUE(std::isfinite(PrintedMeanReturn())) << Stdout();
  EXPECT_THAT(Stdout(), HasSubstr("sac policy"));
}

// The learning tasks from the command line: a task config, its resolved copy beside the run, a
// docking policy flown by `dock --controller policy`, and one-line errors.
TEST_F(TrainCommand, DockingTaskTrainsAndItsPolicyFliesTheDockingEpisodes) {
  const std::string task_config = WriteConfig("task.yaml", "task:\n  test_time_limit: 60\n");
  ASSERT_EQ(Run("train --task docking_mpc --algo ppo --task-config " + task_config +
                " --steps 512 --quiet --out " + Out("run") +
                " --config " + WriteConfig("ppo.yaml", "num_envs: 2\nrollout_steps: 128\n"
                                                        "minibatch_size: 64\nfinal_eval_episodes: 0\n")),
            0)
      << Stderr();
  EXPECT_THAT(ReadFile(dir_ / "run" / "task_config.yaml"), HasSubstr("test_time_limit: 60"));
  // The policy flies its own task (settings from task_config.yaml beside it) in test mode.
  ASSERT_EQ(Run("dock --controller policy --policy " + Out("run/policy.pt") +
                " --fill 0.3 --episodes 2 --seed 1000 --out " + Out("dock")),
            0)
      << Stderr();
  const std::string episodes = ReadFile(dir_ / "dock" / "episodes.csv");
  EXPECT_THAT(episodes, HasSubstr("\n0.3,1000,"));
  EXPECT_THAT(episodes, HasSubstr("\n0.3,1001,"));
  EXPECT_THAT(ReadFile(dir_ / "dock" / "resolved_config.yaml"), HasSubstr("mode: test"));
  EXPECT_THAT(ReadFile(dir_ / "dock" / "table.md"), HasSubstr("| 30 % |"));
}

TEST_F(TrainCommand, LearningTaskInputErrorsAreOneLine) {
  ExpectOneLineError("train --task docking --algo sac --task-config " +
                         WriteConfig("bad.yaml", "task:\n  fill: 1.5\n") + " --out " + Out("r"),
                     {"task.fill", "1.5"});
  ExpectOneLineError("train --task docking --algo sac --task-config " + Out("missing.yaml") +
                         " --out " + Out("r"),
                     {"missing.yaml"});
  ExpectOneLineError("dock --controller policy --out " + Out("d"), {"--policy"});
  ExpectOneLineError("dock --controller policy --policy " + std::string(SLOSHDOCK_SOURCE_DIR) +
                         "/models/pendulum/sac_pendulum_seed1/policy.pt --out " + Out("d"),
                     {"trained on task 'pendulum'"});
  ExpectOneLineError("dock --controller mpc --policy x.pt --out " + Out("d"), {"--policy"});
}

}  // namespace
