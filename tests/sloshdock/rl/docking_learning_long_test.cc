// Re-training a docking method for a short budget (label "long", `scripts/test --long`; issue
// 9): residual SAC-MPC with the shipped settings (configs/rl/sac_docking.yaml,
// configs/tasks/docking_residual.yaml, seed 1) for 30 000 environment steps, about 5 minutes.
// Its validations (10 fixed episodes of the deterministic policy every 10 000 steps) must stay
// at or above a success floor of 0.9 while the agent learns, and its final deterministic
// policy must dock at least 9 of 10 test-mode episodes at 50 % fill. The run is the first
// 30 000 steps of the shipped models/docking/residual_sac_mpc run (the same seed and settings;
// validation leaves training bit-identical), whose validations there read 1.0 at 10 000, 20 000
// and 30 000 steps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/rl/args_fields.h"
#include "sloshdock/rl/policy.h"
#include "sloshdock/rl/train.h"
#include "sloshdock/tasks/docking_task.h"
#include "sloshdock/tasks/task_registry.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

class DockingLearningLong : public train_test::RunFolderTest {};

TEST_F(DockingLearningLong, ResidualSacMpcKeepsDockingWhileItLearns) {
  const std::string source = SLOSHDOCK_SOURCE_DIR;
  const ConfigNode task_config = ConfigNode::LoadFile(source + "/configs/tasks/docking_residual.yaml");
  const std::unique_ptr<tasks::Task> task = tasks::MakeTask("docking_residual", &task_config);
  SacArgs args = LoadArgsFile<SacArgs>(source + "/configs/rl/sac_docking.yaml");
  args.total_steps = 30000;
  args.final_eval_episodes = 0;
  const TrainSummary summary = TrainSac(args, *task, train_test::QuietOptions(Folder("residual")));

  const train_test::Csv csv = train_test::ReadCsv(Folder("residual") + "/progress.csv");
  const int ratio = csv.Column("validation_success_ratio");
  int validations = 0;
  for (const std::vector<double>& row : csv.rows) {
    if (!std::isfinite(row[ratio])) continue;
    ++validations;
    EXPECT_GE(row[ratio], 0.9) << "validation " << validations;
    RecordProperty("validation_" + std::to_string(validations), std::to_string(row[ratio]));
  }
  EXPECT_EQ(validations, 3);
  RecordProperty("wall_seconds", std::to_string(summary.wall_seconds));

  // The final policy in test mode (10 000 s episodes) at 50 % fill on seeds it never trained on.
  const ConfigNode test_mode = ConfigNode::Parse("task:\n  mode: test\n  fill: 0.5\n", "test");
  const std::unique_ptr<tasks::Task> test_task = tasks::MakeTask("docking_residual", &test_mode);
  const Policy policy = Policy::Load(summary.policy_path);
  Eigen::VectorXd obs(test_task->observation_space().dim()), info(test_task->info_names().size());
  Eigen::VectorXd action(test_task->action_space().dim());
  int docked = 0;
  for (std::uint64_t seed = 5000; seed < 5010; ++seed) {
    test_task->Reset(seed, obs);
    tasks::StepOutcome o;
    do {
      policy.Act(obs, action);
      o = test_task->Step(action, obs, info);
    } while (!o.terminated && !o.truncated);
    if (info[0] == 1.0) ++docked;  // "success"
  }
  RecordProperty("docked_of_10", std::to_string(docked));
  EXPECT_GE(docked, 9);
}

}  // namespace
}  // namespace sloshdock::rl
