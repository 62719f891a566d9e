// PPO end to end on Pendulum with small networks (about a second per run): the run folder's
// files, finite losses, the exported policy, bit-identical reruns (also across thread counts),
// an exact checkpoint/resume round trip, and the errors of a mismatched or broken checkpoint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/types.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/ppo_args.h"
#include "sloshdock/rl/algorithms/sac_args.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "sloshdock/tasks/vector_env.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

using ::testing::HasSubstr;
using train_test::PolicyActor;
using train_test::ReadCsv;
using train_test::QuietOptions;
using train_test::RunFolderTest;
namespace fs = std::filesystem;

PpoArgs SmallArgs() { return train_test::SmallPpoArgs(); }

// Both runs: same log, actor, and agent parameters (all networks and log_std).
void ExpectSameRun(const std::string& a, const std::string& b) {
  train_test::ExpectSameRun(a, b, {"agent"});
}

class PpoTrainTest : public RunFolderTest {};

TEST_F(PpoTrainTest, SmokeRunWritesFilesWithFiniteLossesAndALoadablePolicy) {
  const std::string folder = Folder("run");
  const PpoArgs args = SmallArgs();
  const TrainSummary summary = TrainPpo(args, tasks::PendulumTask(), QuietOptions(folder));
  for (const char* file :
       {"resolved_config.yaml", "progress.csv", "checkpoint.pt", "policy.pt", "summary.json"}) {
    EXPECT_TRUE(fs::exists(folder + "/" + file)) << file;
  }
  EXPECT_EQ(summary.steps, 2048);
  // 2 copies x 1024 steps each: 5 episodes of 200 steps per copy finished.
  EXPECT_EQ(summary.episodes, 10);

  const train_test::Csv csv = ReadCsv(folder + "/progress.csv");
  ASSERT_EQ(csv.rows.size(), 8u);
  for (const char* column : {"policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction",
                             "explained_variance", "learning_rate"}) {
    const int c = csv.Column(column);
    for (const auto& row : csv.rows) EXPECT_TRUE(std::isfinite(row[c])) << column;
  }
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    EXPECT_EQ(csv.rows[k][csv.Column("iteration")], k + 1.0);
    EXPECT_EQ(csv.rows[k][csv.Column("steps")], 256.0 * (k + 1));
    EXPECT_GE(csv.rows[k][csv.Column("epochs")], 0.0);
    EXPECT_LE(csv.rows[k][csv.Column("epochs")], 2.0);
    EXPECT_GE(csv.rows[k][csv.Column("approx_kl")], 0.0);
  }
  // The entropy of the state-independent Gaussian starts at log_std 0: 0.5 log(2 pi e) = 1.419.
  EXPECT_NEAR(csv.rows[0][csv.Column("entropy")], 0.5 * std::log(2 * M_PI * M_E), 0.05);

  const nlohmann::json json = nlohmann::json::parse(train_test::ReadFile(folder + "/summary.json"));
  EXPECT_EQ(json.at("algorithm").get<std::string>(), "ppo");
  EXPECT_EQ(json.at("task").get<std::string>(), "pendulum");
  EXPECT_EQ(json.at("steps").get<std::int64_t>(), 2048);
  ASSERT_EQ(json.at("eval_returns").size(), 2u);
  EXPECT_DOUBLE_EQ(json.at("eval_return_mean").get<double>(), summary.eval_return_mean);

  ASSERT_EQ(summary.eval_returns.size(), 2u);
  train_test::ExpectExportedPolicyMatchesSummary(folder, "ppo", args.seed, summary);
}

TEST_F(PpoTrainTest, SameArgsGiveBitIdenticalRuns) {
  const PpoArgs args = SmallArgs();
  const TrainSummary a = TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("a")));
  const TrainSummary b = TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("b")));
  ExpectSameRun(Folder("a"), Folder("b"));
  EXPECT_EQ(a.eval_returns, b.eval_returns);
  // And the seed matters (otherwise the comparison above proves nothing).
  PpoArgs other = args;
  other.seed = 2;
  TrainPpo(other, tasks::PendulumTask(), QuietOptions(Folder("c")));
  EXPECT_FALSE(torch::equal(PolicyActor(Folder("a") + "/policy.pt"),
                            PolicyActor(Folder("c") + "/policy.pt")));
}

TEST_F(PpoTrainTest, ResultsDoNotDependOnTheNumberOfThreads) {
  PpoArgs args = SmallArgs();
  args.num_envs = 4;
  args.rollout_steps = 64;
  args.num_threads = 1;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("one")));
  args.num_threads = 2;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("two")));
  ExpectSameRun(Folder("one"), Folder("two"));
}

TEST_F(PpoTrainTest, ResumeFromAHalfwayCheckpointReproducesTheUninterruptedRun) {
  const PpoArgs full = SmallArgs();
  TrainPpo(full, tasks::PendulumTask(), QuietOptions(Folder("full")));
  PpoArgs half = full;
  half.total_steps = full.total_steps / 2;  // 4 iterations, checkpoint after each
  TrainPpo(half, tasks::PendulumTask(), QuietOptions(Folder("resumed")));
  ASSERT_EQ(ReadCsv(Folder("resumed") + "/progress.csv").rows.size(), 4u);
  const TrainSummary resumed =
      TrainPpo(full, tasks::PendulumTask(), QuietOptions(Folder("resumed"), /*resume=*/true));
  EXPECT_EQ(resumed.steps, full.total_steps);
  EXPECT_EQ(resumed.episodes, 10);
  ExpectSameRun(Folder("full"), Folder("resumed"));
}

TEST_F(PpoTrainTest, ResumeWithADifferentNetworkSaysTheCheckpointDoesNotMatch) {
  PpoArgs args = SmallArgs();
  args.total_steps = 512;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("run")));
  PpoArgs other = args;
  other.total_steps = 1024;
  other.actor_hidden = {16};
  try {
    TrainPpo(other, tasks::PendulumTask(), QuietOptions(Folder("run"), true));
    ADD_FAILURE() << "resumed a checkpoint of another network";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not match"));
    EXPECT_THAT(e.what(), HasSubstr("checkpoint.pt"));
  }
}

TEST_F(PpoTrainTest, ResumeWithAnotherNumberOfEnvsIsAnInputError) {
  PpoArgs args = SmallArgs();
  args.total_steps = 512;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("run")));
  PpoArgs other = args;
  other.num_envs = 4;
  other.rollout_steps = 64;
  other.total_steps = 1024;
  EXPECT_THROW(TrainPpo(other, tasks::PendulumTask(), QuietOptions(Folder("run"), true)), InputError);
}

TEST_F(PpoTrainTest, ResumeWithoutACheckpointIsAnInputError) {
  try {
    TrainPpo(SmallArgs(), tasks::PendulumTask(), QuietOptions(Folder("empty"), true));
    ADD_FAILURE() << "resumed from nothing";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("checkpoint.pt"));
  }
}

TEST_F(PpoTrainTest, ResumeFromATruncatedCheckpointIsAnInputError) {
  PpoArgs args = SmallArgs();
  args.total_steps = 512;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("run")));
  const std::string checkpoint = Folder("run") + "/checkpoint.pt";
  fs::resize_file(checkpoint, fs::file_size(checkpoint) / 2);
  args.total_steps = 1024;
  try {
    TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("run"), true));
    ADD_FAILURE() << "resumed a truncated checkpoint";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("checkpoint.pt"));
  }
}

TEST_F(PpoTrainTest, SacCannotResumeAPpoCheckpoint) {
  PpoArgs args = SmallArgs();
  args.total_steps = 512;
  TrainPpo(args, tasks::PendulumTask(), QuietOptions(Folder("run")));
  SacArgs sac;
  sac.total_steps = 600;
  sac.actor_hidden = {32, 32};
  sac.critic_hidden = {32, 32};
  sac.final_eval_episodes = 0;
  try {
    TrainSac(sac, tasks::PendulumTask(), QuietOptions(Folder("run"), true));
    ADD_FAILURE() << "SAC resumed a PPO checkpoint";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ppo"));
  }
}

}  // namespace
}  // namespace sloshdock::rl
