// A few hundred PPO and SAC steps on every docking and planar task: the losses stay finite and a
// policy file comes out that the task accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sloshdock/tasks/task_registry.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

using train_test::ReadCsv;

const char* const kTasks[] = {"docking", "docking_mpc", "docking_residual", "planar_lab",
                              "planar_lab_mpc"};

// The loss columns of every progress row after `after_steps` (SAC: no update before
// learning_starts) are finite.
void ExpectFiniteColumns(const std::string& progress, const std::vector<std::string>& columns,
                         double after_steps) {
  const train_test::Csv csv = ReadCsv(progress);
  ASSERT_FALSE(csv.rows.empty()) << progress;
  const int steps = csv.Column("steps");
  int checked = 0;
  for (const std::vector<double>& row : csv.rows) {
    if (row[steps] <= after_steps) continue;
    ++checked;
    for (const std::string& name : columns) {
      EXPECT_TRUE(std::isfinite(row[csv.Column(name)])) << progress << " " << name;
    }
  }
  EXPECT_GT(checked, 0) << progress;
}

class TaskTraining : public train_test::RunFolderTest {};

TEST_F(TaskTraining, PpoStepsGiveFiniteLosses) {
  for (const char* name : kTasks) {
    const std::unique_ptr<tasks::Task> task = tasks::MakeTask(name);
    PpoArgs args;
    args.total_steps = 256;
    args.num_envs = 2;
    args.num_threads = 2;
    args.rollout_steps = 64;
    args.minibatch_size = 64;
    args.update_epochs = 2;
    args.final_eval_episodes = 0;
    RunOptions run;
    run.out_dir = Folder(std::string("ppo_") + name);
    run.progress = false;
    const TrainSummary summary = TrainPpo(args, *task, run);
    EXPECT_EQ(summary.steps, 256) << name;
    ExpectFiniteColumns(run.out_dir + "/progress.csv", {"policy_loss", "value_loss"}, 0.0);
    const Policy policy = Policy::Load(summary.policy_path);
    EXPECT_EQ(policy.task_name(), name);
    EXPECT_EQ(policy.observation_dim(), task->observation_space().dim());
  }
}

TEST_F(TaskTraining, SacStepsGiveFiniteLosses) {
  for (const char* name : kTasks) {
    const std::unique_ptr<tasks::Task> task = tasks::MakeTask(name);
    SacArgs args;
    args.total_steps = 300;
    args.learning_starts = 100;
    args.batch_size = 64;
    args.buffer_size = 1000;
    args.log_every = 100;
    args.checkpoint_every = 300;
    args.final_eval_episodes = 0;
    RunOptions run;
    run.out_dir = Folder(std::string("sac_") + name);
    run.progress = false;
    const TrainSummary summary = TrainSac(args, *task, run);
    EXPECT_EQ(summary.steps, 300) << name;
    ExpectFiniteColumns(run.out_dir + "/progress.csv", {"critic_loss", "actor_loss"}, args.learning_starts);
  }
}

}  // namespace
}  // namespace sloshdock::rl
