// The Pendulum-v1 learning checks in full (label "long"; run with scripts/test --long): mean return
// of 100 deterministic evaluation episodes on Pendulum-v1 for three seeds each of
//   SAC, 64-64, batch 256, lr 1e-3, 20 000 steps (configs/rl/sac_pendulum.yaml)       >= -200
//   PPO, within 1 000 000 steps (configs/rl/ppo_pendulum.yaml)                        >= -250
//   SAC with the paper's 256-128-64 networks, 20 000 steps (sac_pendulum_paper_net)   >= -250
// Reference libraries reach about -140 to -200 (docs/rl.md, "Reference figures of other
// libraries").
#include <gtest/gtest.h>

#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

using train_test::RunFolderTest;

class PendulumAcceptance : public RunFolderTest,
                           public ::testing::WithParamInterface<std::uint64_t> {};

std::string Config(const std::string& name) {
  return std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/rl/" + name;
}

TEST_P(PendulumAcceptance, Sac64x64ReachesMinus200In20kSteps) {
  SacArgs args = LoadArgsFile<SacArgs>(Config("sac_pendulum.yaml"));
  args.seed = GetParam();
  const TrainSummary s = TrainSac(args, tasks::PendulumTask(), train_test::QuietOptions(Folder("sac")));
  RecordProperty("eval_return_mean", std::to_string(s.eval_return_mean));
  ASSERT_EQ(s.eval_returns.size(), 100u);
  EXPECT_GE(s.eval_return_mean, -200.0);
}

TEST_P(PendulumAcceptance, PpoReachesMinus250Within1MSteps) {
  PpoArgs args = LoadArgsFile<PpoArgs>(Config("ppo_pendulum.yaml"));
  args.seed = GetParam();
  const TrainSummary s = TrainPpo(args, tasks::PendulumTask(), train_test::QuietOptions(Folder("ppo")));
  EXPECT_LE(s.steps, 1000000);
  RecordProperty("eval_return_mean", std::to_string(s.eval_return_mean));
  ASSERT_EQ(s.eval_returns.size(), 100u);
  EXPECT_GE(s.eval_return_mean, -250.0);
}

TEST_P(PendulumAcceptance, SacWithPaperNetworksReachesMinus250In20kSteps) {
  SacArgs args = LoadArgsFile<SacArgs>(Config("sac_pendulum_paper_net.yaml"));
  args.seed = GetParam();
  const TrainSummary s = TrainSac(args, tasks::PendulumTask(), train_test::QuietOptions(Folder("sac_paper")));
  RecordProperty("eval_return_mean", std::to_string(s.eval_return_mean));
  ASSERT_EQ(s.eval_returns.size(), 100u);
  EXPECT_GE(s.eval_return_mean, -250.0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PendulumAcceptance, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace sloshdock::rl
