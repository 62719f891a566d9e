// SAC end to end on Pendulum with small networks (600 steps, 400 updates: about a second per
// run): the run folder's files, losses finite once learning starts (and absent before), the
// exported policy, bit-identical reruns, an exact checkpoint/resume round trip with the replay
// buffer, and the errors of a mismatched or broken checkpoint.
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
using train_test::CsvWithoutTiming;
using train_test::PolicyActor;
using train_test::ReadCsv;
using train_test::QuietOptions;
using train_test::RunFolderTest;
namespace fs = std::filesystem;

SacArgs SmallArgs() { return train_test::SmallSacArgs(); }

// Both runs: same log, actor, critics, target critics and critic optimiser state.
void ExpectSameRun(const std::string& a, const std::string& b) {
  train_test::ExpectSameRun(a, b, {"actor", "critic", "critic_target", "critic.adam_v"});
}

class SacTrainTest : public RunFolderTest {};

TEST_F(SacTrainTest, SmokeRunWritesFilesWithFiniteLossesAndALoadablePolicy) {
  const std::string folder = Folder("run");
  const SacArgs args = SmallArgs();
  const TrainSummary summary = TrainSac(args, tasks::PendulumTask(), QuietOptions(folder));
  for (const char* file :
       {"resolved_config.yaml", "progress.csv", "checkpoint.pt", "policy.pt", "summary.json"}) {
    EXPECT_TRUE(fs::exists(folder + "/" + file)) << file;
  }
  EXPECT_EQ(summary.steps, 600);
  EXPECT_EQ(summary.episodes, 3);

  const train_test::Csv csv = ReadCsv(folder + "/progress.csv");
  ASSERT_EQ(csv.rows.size(), 6u);
  const std::vector<const char*> losses = {"critic_loss", "actor_loss", "alpha",
                                           "alpha_loss",  "entropy",    "q_mean"};
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const auto& row = csv.rows[k];
    EXPECT_EQ(row[csv.Column("steps")], 100.0 * (k + 1));
    if (row[csv.Column("steps")] >= args.learning_starts) {
      for (const char* column : losses) {
        EXPECT_TRUE(std::isfinite(row[csv.Column(column)])) << column << " at row " << k;
      }
      EXPECT_GE(row[csv.Column("critic_loss")], 0.0);
    } else {
      // No update before learning starts: no critic loss yet, alpha still the initial 1.
      EXPECT_TRUE(std::isnan(row[csv.Column("critic_loss")]));
      EXPECT_EQ(row[csv.Column("alpha")], 1.0);
    }
  }
  // Alpha was tuned (the entropy is above the target -1 at the start, so alpha falls).
  EXPECT_LT(csv.rows.back()[csv.Column("alpha")], 1.0);

  const nlohmann::json json =
      nlohmann::json::parse(train_test::ReadFile(folder + "/summary.json"));
  EXPECT_EQ(json.at("algorithm").get<std::string>(), "sac");
  EXPECT_EQ(json.at("steps").get<std::int64_t>(), 600);
  ASSERT_EQ(json.at("eval_returns").size(), 2u);

  ASSERT_EQ(summary.eval_returns.size(), 2u);
  train_test::ExpectExportedPolicyMatchesSummary(folder, "sac", args.seed, summary);
}

TEST_F(SacTrainTest, SameArgsGiveBitIdenticalRuns) {
  const SacArgs args = SmallArgs();
  const TrainSummary a = TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("a")));
  const TrainSummary b = TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("b")));
  ExpectSameRun(Folder("a"), Folder("b"));
  EXPECT_EQ(a.eval_returns, b.eval_returns);
  SacArgs other = args;
  other.seed = 2;
  TrainSac(other, tasks::PendulumTask(), QuietOptions(Folder("c")));
  EXPECT_FALSE(torch::equal(PolicyActor(Folder("a") + "/policy.pt"),
                            PolicyActor(Folder("c") + "/policy.pt")));
}

TEST_F(SacTrainTest, RewardScaleScalesTheCriticsTargets) {
  // Pendulum pays about -1 to -16 per step, so the critics' mean Q after 600 steps is clearly
  // negative; with the rewards scaled by 1e-6 only the entropy bonus is left in the targets and
  // the critics stay near zero. The logged returns are the task's own, unscaled.
  SacArgs args = SmallArgs();
  args.autotune_entropy = false;
  args.initial_alpha = 1e-3;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("plain")));
  args.reward_scale = 1e-6;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("scaled")));
  const train_test::Csv plain = train_test::ReadCsv(Folder("plain") + "/progress.csv");
  const train_test::Csv scaled = train_test::ReadCsv(Folder("scaled") + "/progress.csv");
  const double q_plain = plain.rows.back()[plain.Column("q_mean")];
  const double q_scaled = scaled.rows.back()[scaled.Column("q_mean")];
  EXPECT_LT(q_plain, -1.0);
  EXPECT_LT(std::fabs(q_scaled), 0.05 * std::fabs(q_plain)) << q_scaled << " vs " << q_plain;
  // The row at step 200 (the first finished episode, flown with the random actions before
  // learning starts) logs the same, unscaled return in both runs.
  const auto return_at_200 = [](const train_test::Csv& csv) {
    for (const std::vector<double>& row : csv.rows) {
      if (row[csv.Column("steps")] == 200.0) return row[csv.Column("return_mean")];
    }
    return std::nan("");
  };
  EXPECT_LT(return_at_200(plain), -100.0);
  EXPECT_EQ(return_at_200(plain), return_at_200(scaled));
}

TEST_F(SacTrainTest, ResultsDoNotDependOnTheNumberOfThreads) {
  SacArgs args = SmallArgs();
  args.num_envs = 3;
  args.total_steps = 600;  // 200 steps of 3 copies
  args.num_threads = 1;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("one")));
  args.num_threads = 2;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("two")));
  ExpectSameRun(Folder("one"), Folder("two"));
}

TEST_F(SacTrainTest, ResumeWithTheReplayBufferReproducesTheUninterruptedRun) {
  const SacArgs full = SmallArgs();
  TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("full")));
  SacArgs half = full;
  half.total_steps = 300;  // a multiple of checkpoint_every and log_every
  TrainSac(half, tasks::PendulumTask(), QuietOptions(Folder("resumed")));
  ASSERT_EQ(ReadCsv(Folder("resumed") + "/progress.csv").rows.size(), 3u);
  const TrainSummary resumed =
      TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("resumed"), /*resume=*/true));
  EXPECT_EQ(resumed.steps, 600);
  EXPECT_EQ(resumed.episodes, 3);
  ExpectSameRun(Folder("full"), Folder("resumed"));
}

TEST_F(SacTrainTest, AFractionalUpdateRateMakesItsShareOfStepsAndResumesExactly) {
  // updates_per_step 0.5 with 2 copies: one gradient step per vector step from the one that
  // reaches learning_starts (step 200) to step 600, so 201 steps where the rate 1 makes 402; the
  // resumed run makes the same.
  SacArgs full = SmallArgs();
  full.num_envs = 2;
  full.updates_per_step = 0.5;
  TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("full")));
  const auto updates = [](const std::string& folder) {
    const CheckpointReader reader(folder + "/checkpoint.pt", "sloshdock-checkpoint-v1",
                                  "checkpoint");
    return std::stoll(reader.GetText("updates"));
  };
  EXPECT_EQ(updates(Folder("full")), 201);
  SacArgs half = full;
  half.total_steps = 300;
  TrainSac(half, tasks::PendulumTask(), QuietOptions(Folder("resumed")));
  EXPECT_EQ(updates(Folder("resumed")), 51);
  TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("resumed"), /*resume=*/true));
  EXPECT_EQ(updates(Folder("resumed")), 201);
  ExpectSameRun(Folder("full"), Folder("resumed"));
  // Against the rate 1: other training.
  SacArgs every = full;
  every.updates_per_step = 1.0;
  TrainSac(every, tasks::PendulumTask(), QuietOptions(Folder("every")));
  EXPECT_EQ(updates(Folder("every")), 402);
}

TEST_F(SacTrainTest, ResumeWithoutTheReplayBufferContinuesButDoesNotReproduce) {
  // The documented limit of train.h, and a check that the comparison above can fail: a
  // resume that refills the buffer from scratch trains on other data.
  SacArgs full = SmallArgs();
  full.checkpoint_replay_buffer = false;
  TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("full")));
  SacArgs half = full;
  half.total_steps = 300;
  TrainSac(half, tasks::PendulumTask(), QuietOptions(Folder("resumed")));
  TrainSac(full, tasks::PendulumTask(), QuietOptions(Folder("resumed"), true));
  const std::vector<std::string> a = CsvWithoutTiming(Folder("full") + "/progress.csv");
  const std::vector<std::string> b = CsvWithoutTiming(Folder("resumed") + "/progress.csv");
  ASSERT_EQ(a.size(), 7u);
  ASSERT_EQ(b.size(), 7u);
  // Header and the three rows logged before the checkpoint are restored exactly.
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(a[k], b[k]) << "line " << k;
  EXPECT_NE(a[6], b[6]);
  EXPECT_FALSE(torch::equal(PolicyActor(Folder("full") + "/policy.pt"),
                            PolicyActor(Folder("resumed") + "/policy.pt")));
}

TEST_F(SacTrainTest, ResumeWithADifferentNetworkSaysTheCheckpointDoesNotMatch) {
  SacArgs args = SmallArgs();
  args.total_steps = 300;
  args.final_eval_episodes = 0;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("run")));
  SacArgs other = args;
  other.total_steps = 600;
  other.actor_hidden = {16};
  try {
    TrainSac(other, tasks::PendulumTask(), QuietOptions(Folder("run"), true));
    ADD_FAILURE() << "resumed a checkpoint of another network";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not match"));
    EXPECT_THAT(e.what(), HasSubstr("checkpoint.pt"));
  }
}

TEST_F(SacTrainTest, ResumeWithoutACheckpointOrFromATruncatedOneIsAnInputError) {
  SacArgs args = SmallArgs();
  EXPECT_THROW(TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("empty"), true)), InputError);
  args.total_steps = 300;
  args.final_eval_episodes = 0;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("run")));
  const std::string checkpoint = Folder("run") + "/checkpoint.pt";
  fs::resize_file(checkpoint, fs::file_size(checkpoint) / 2);
  args.total_steps = 600;
  try {
    TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("run"), true));
    ADD_FAILURE() << "resumed a truncated checkpoint";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("checkpoint.pt"));
  }
}

TEST_F(SacTrainTest, PpoCannotResumeASacCheckpoint) {
  SacArgs args = SmallArgs();
  args.total_steps = 300;
  args.final_eval_episodes = 0;
  TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("run")));
  PpoArgs ppo;
  ppo.num_envs = 1;
  ppo.rollout_steps = 64;
  ppo.total_steps = 128;
  ppo.minibatch_size = 64;
  ppo.final_eval_episodes = 0;
  try {
    TrainPpo(ppo, tasks::PendulumTask(), QuietOptions(Folder("run"), true));
    ADD_FAILURE() << "PPO resumed a SAC checkpoint";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sac"));
  }
}

}  // namespace
}  // namespace sloshdock::rl
