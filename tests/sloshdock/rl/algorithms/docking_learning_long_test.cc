// Re-training docking methods for a short budget (label "long", `scripts/test --long`):
// residual SAC-MPC, PPO-MPC, standalone PPO and standalone SAC. First, residual SAC-MPC with the
// shipped settings (configs/rl/sac_docking_residual.yaml, configs/tasks/docking_residual.yaml,
// seed 1) for 30 000 environment steps, about 5 minutes. Its validations (10 fixed episodes of
// the deterministic policy every 10 000 steps) must stay at or above a success floor of 0.9
// while the agent learns, and its final deterministic policy must dock at least 9 of 10
// test-mode episodes at 50 % fill. The run is the first 30 000 steps of the shipped
// models/docking/residual_sac_mpc run (the same seed and settings; validation leaves training
// bit-identical), whose validations there read 1.0 at 10 000, 20 000 and 30 000 steps; the
// shipped policy is the one of step 30 000, its best validation (keep_best_validation).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/docking_task.h"
#include "sloshdock/tasks/task_registry.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

class DockingLearningLong : public train_test::RunFolderTest {
 protected:
  // Expects every validation in `run`'s progress.csv at or above `floor` and `count` of them;
  // records each as a test property.
  void ExpectValidationsAtLeast(const std::string& run, double floor, int count) {
    const train_test::Csv csv = train_test::ReadCsv(Folder(run) + "/progress.csv");
    const int ratio = csv.Column("validation_success_ratio");
    const int step = csv.Column("validation_step");
    int validations = 0;
    for (const std::vector<double>& row : csv.rows) {
      // Rows without a validation leave its cells empty (read as 0, or NaN).
      if (!(row[step] > 0.0) || !std::isfinite(row[ratio])) continue;
      ++validations;
      EXPECT_GE(row[ratio], floor) << run << " validation " << validations;
      RecordProperty(run + "_validation_" + std::to_string(validations), std::to_string(row[ratio]));
    }
    EXPECT_EQ(validations, count);
  }
};

// The shipped standalone docking task (configs/tasks/docking.yaml) for a run of `steps` that
// replays the first `steps` of a shipped run of `shipped_steps`: the curriculum's fraction is
// scaled by shipped_steps / steps, so that its starts move out on the shipped run's schedule.
tasks::DockingTask ShippedStandaloneTaskForShortRun(std::int64_t shipped_steps, std::int64_t steps) {
  tasks::DockingTaskSpec spec = tasks::DefaultDockingTaskSpec(tasks::DockingTaskKind::kStandalone);
  tasks::ReadDockingTaskSpec(
      ConfigNode::LoadFile(std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/tasks/docking.yaml"), &spec);
  spec.curriculum_fraction *= static_cast<double>(shipped_steps) / static_cast<double>(steps);
  return tasks::DockingTask(spec);
}

TEST_F(DockingLearningLong, ResidualSacMpcKeepsDockingWhileItLearns) {
  const std::string source = SLOSHDOCK_SOURCE_DIR;
  const ConfigNode task_config = ConfigNode::LoadFile(source + "/configs/tasks/docking_residual.yaml");
  const std::unique_ptr<tasks::Task> task = tasks::MakeTask("docking_residual", &task_config);
  SacArgs args = LoadArgsFile<SacArgs>(source + "/configs/rl/sac_docking_residual.yaml");
  args.total_steps = 30000;
  args.final_eval_episodes = 0;
  const TrainSummary summary = TrainSac(args, *task, train_test::QuietOptions(Folder("residual")));
  ExpectValidationsAtLeast("residual", 0.9, 3);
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

// The RL-MPC method PPO-MPC re-trained with the shipped settings (configs/rl/ppo_docking_mpc.yaml,
// configs/tasks/docking_mpc.yaml, seed 1) for 100 000 steps after its 20 000 guided pre-training
// steps, about 2 minutes: the first 100 000 steps of the shipped models/docking/ppo_mpc run, whose
// validations there read 1.0 at 51 200 and 100 352 steps. Floor: both validations at least 0.8.
TEST_F(DockingLearningLong, PpoMpcDocksAfterAShortBudget) {
  const std::string source = SLOSHDOCK_SOURCE_DIR;
  const ConfigNode task_config = ConfigNode::LoadFile(source + "/configs/tasks/docking_mpc.yaml");
  const std::unique_ptr<tasks::Task> task = tasks::MakeTask("docking_mpc", &task_config);
  PpoArgs args = LoadArgsFile<PpoArgs>(source + "/configs/rl/ppo_docking_mpc.yaml");
  args.total_steps = 100352;
  args.final_eval_episodes = 0;
  const TrainSummary summary = TrainPpo(args, *task, train_test::QuietOptions(Folder("ppo_mpc")));
  ExpectValidationsAtLeast("ppo_mpc", 0.8, 2);
  RecordProperty("wall_seconds", std::to_string(summary.wall_seconds));
}

// The standalone method PPO (RL alone: no MPC anywhere) re-trained with the shipped settings
// (configs/rl/ppo_docking.yaml, configs/tasks/docking.yaml, seed 1) for its first 1 003 520 steps,
// about 1.5 minutes, with the curriculum's fraction scaled by 10 000 000 / 1 003 520 so that its
// starts move out on the shipped run's schedule: the first million steps of the shipped
// models/docking/ppo run, whose validation there read 0.8 at 1 003 520 steps (validation always
// flies the full start region). Floor: that validation at least 0.7.
TEST_F(DockingLearningLong, StandalonePpoDocksAfterAShortBudget) {
  const std::string source = SLOSHDOCK_SOURCE_DIR;
  PpoArgs args = LoadArgsFile<PpoArgs>(source + "/configs/rl/ppo_docking.yaml");
  const tasks::DockingTask task = ShippedStandaloneTaskForShortRun(args.total_steps, 1003520);
  args.total_steps = 1003520;
  args.final_eval_episodes = 0;
  const TrainSummary summary = TrainPpo(args, task, train_test::QuietOptions(Folder("ppo")));
  ExpectValidationsAtLeast("ppo", 0.7, 1);
  RecordProperty("wall_seconds", std::to_string(summary.wall_seconds));
}

// Standalone SAC on the shipped settings (configs/rl/sac_docking.yaml: 4 copies, one gradient
// step per vector step; configs/tasks/docking.yaml, seed 1) for its first 300 000 steps, about
// 10 minutes, with the curriculum's fraction scaled by total_steps / 300 000 as above: the first
// 300 000 steps of the shipped models/docking/sac run, whose validation there read 0.9 at
// 300 000 steps. One validation, at the end (validation leaves training alone). Floor 0.7.
TEST_F(DockingLearningLong, StandaloneSacDocksAfterAShortBudget) {
  const std::string source = SLOSHDOCK_SOURCE_DIR;
  SacArgs args = LoadArgsFile<SacArgs>(source + "/configs/rl/sac_docking.yaml");
  const tasks::DockingTask task = ShippedStandaloneTaskForShortRun(args.total_steps, 300000);
  args.total_steps = 300000;
  args.validation_every = args.total_steps;
  args.checkpoint_every = args.total_steps;
  args.final_eval_episodes = 0;
  const TrainSummary summary = TrainSac(args, task, train_test::QuietOptions(Folder("sac")));
  ExpectValidationsAtLeast("sac", 0.7, 1);
  RecordProperty("wall_seconds", std::to_string(summary.wall_seconds));
}

}  // namespace
}  // namespace sloshdock::rl
