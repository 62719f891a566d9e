// Learning on the known task, fast versions for CI (the full acceptance runs are in
// pendulum_learning_long_test.cc): the shipped Pendulum configs, shortened, must already beat a
// random policy (about -1200 on Pendulum-v1) by a wide margin. Deterministic: fixed seeds.
//
// Reference curves (docs/rl.md, "Reference figures of other libraries"): Stable-Baselines3's SAC is
// at -264 after 4 000 steps and -106 after 6 000; our PPO config is near -200 after 90 000 steps.
// The thresholds below sit well short of those figures, so they test that learning happens, not a
// lucky seed.
//
// SAC runs 10 000 steps: at 6 000 the shipped config is still at the edge of learning. Measured
// on 2026-12-21 (100 evaluation episodes, seeds 1-4): -514, -147, -431, -143 after 6 000 steps,
// each episode either swung up (about -120) or not (about -1 200); seeds 1 and 3 reach -151 and
// -146 after 10 000. The 6 000-step test passed only while its seed's last bits fell that way.
#include <gtest/gtest.h>

#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

using train_test::RunFolderTest;

class PendulumLearning : public RunFolderTest {};

TEST_F(PendulumLearning, SacWithTheShippedConfigLearnsWithinTenThousandSteps) {
  SacArgs args = LoadArgsFile<SacArgs>(std::string(SLOSHDOCK_SOURCE_DIR) +
                                       "/configs/rl/sac_pendulum.yaml");
  args.total_steps = 10000;
  args.final_eval_episodes = 20;
  const RunOptions options = train_test::QuietOptions(Folder("sac"));
  const TrainSummary summary = TrainSac(args, tasks::PendulumTask(), options);
  RecordProperty("eval_return_mean", std::to_string(summary.eval_return_mean));
  EXPECT_GT(summary.eval_return_mean, -400.0);
}

TEST_F(PendulumLearning, PpoWithTheShippedConfigLearnsWithinOneHundredThousandSteps) {
  PpoArgs args = LoadArgsFile<PpoArgs>(std::string(SLOSHDOCK_SOURCE_DIR) +
                                       "/configs/rl/ppo_pendulum.yaml");
  args.total_steps = 102400;  // 25 iterations of 8 x 512 steps
  args.final_eval_episodes = 20;
  const RunOptions options = train_test::QuietOptions(Folder("ppo"));
  const TrainSummary summary = TrainPpo(args, tasks::PendulumTask(), options);
  RecordProperty("eval_return_mean", std::to_string(summary.eval_return_mean));
  EXPECT_GT(summary.eval_return_mean, -400.0);
}

}  // namespace
}  // namespace sloshdock::rl
