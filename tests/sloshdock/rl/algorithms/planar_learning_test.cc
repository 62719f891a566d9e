// A short learning check on the planar lab task for CI: PPO with the paper's settings, trained for
// 204 800 steps (about 16 s), beats the same network after one iteration (practically untrained:
// target_kl 0.001 stops its epochs early) by a clear margin on the same 20 fixed evaluation seeds.
// Deterministic: fixed run and episode seeds.
//
// Measured (2026-12-16): one iteration 7 867 (its near-zero mean action already collects part
// of the rotation bonus, worth up to 30 000 over a 60 s episode), 204 800 steps 29 981; the
// bound below is a quarter of that gain, so it tests that learning happens. (At 102 400 steps
// the return was still 10 658.)
#include <gtest/gtest.h>

#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/task_registry.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

class PlanarLearning : public train_test::RunFolderTest {
 protected:
  // Mean deterministic return of the run's policy after `steps` training steps.
  double TrainAndEvaluate(const tasks::Task& task, std::int64_t steps, const std::string& folder) {
    PpoArgs args = LoadArgsFile<PpoArgs>(std::string(SLOSHDOCK_SOURCE_DIR) +
                                         "/configs/rl/ppo_paper.yaml");
    args.total_steps = steps;
    args.final_eval_episodes = 0;
    const TrainSummary summary = TrainPpo(args, task, train_test::QuietOptions(Folder(folder)));
    const EvaluationResult eval = EvaluatePolicy(Policy::Load(summary.policy_path), task, 20, 4242);
    RecordProperty(folder + "_return_mean", std::to_string(eval.mean));
    return eval.mean;
  }
};

TEST_F(PlanarLearning, ShortPpoTrainingBeatsAnUntrainedPolicy) {
  const std::unique_ptr<tasks::Task> task = tasks::MakeTask("planar_lab");
  const double untrained = TrainAndEvaluate(*task, 2048, "one_iteration");
  const double trained = TrainAndEvaluate(*task, 204800, "trained");
  EXPECT_GT(trained, untrained + 5000.0) << "untrained " << untrained << ", trained " << trained;
}

}  // namespace
}  // namespace sloshdock::rl
