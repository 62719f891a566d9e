// The planar lab tasks at their real training length (label "long", `scripts/test --long`): PPO and
// PPO-MPC with configs/rl/ppo_planar_lab.yaml (3 000 000 steps, the shipped models' run) must beat
// the one-iteration policy on the same 20 evaluation seeds by at least the CI check's margin, and
// PPO-MPC must end with a validation success of at least 0.8 (the shipped run,
// models/planar_lab/ppo_mpc: 0.95 at each of its last three validations; PPO alone stays at 0: it
// holds the heading but not the position). Wall time and the last validation success ratio are
// recorded (the training-time target is 30 minutes per planar policy, docs/rl.md; no timing is
// asserted).
#include <gtest/gtest.h>

#include <string>

#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/task_registry.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

class PlanarLearningLong : public train_test::RunFolderTest {
 protected:
  struct Outcome {
    double return_mean = 0.0;
    double wall_seconds = 0.0;
    double last_success_ratio = 0.0;
  };
  Outcome Train(const std::string& task_name, std::int64_t steps, const std::string& folder) {
    const std::unique_ptr<tasks::Task> task = tasks::MakeTask(task_name);
    PpoArgs args = LoadArgsFile<PpoArgs>(std::string(SLOSHDOCK_SOURCE_DIR) +
                                         "/configs/rl/ppo_planar_lab.yaml");
    if (steps > 0) args.total_steps = steps;
    args.final_eval_episodes = 0;
    const TrainSummary summary = TrainPpo(args, *task, train_test::QuietOptions(Folder(folder)));
    Outcome outcome;
    outcome.return_mean = EvaluatePolicy(Policy::Load(summary.policy_path), *task, 20, 4242).mean;
    outcome.wall_seconds = summary.wall_seconds;
    const train_test::Csv csv = train_test::ReadCsv(Folder(folder) + "/progress.csv");
    const int ratio = csv.Column("validation_success_ratio");
    for (const std::vector<double>& row : csv.rows) {
      if (std::isfinite(row[ratio])) outcome.last_success_ratio = row[ratio];
    }
    RecordProperty(folder + "_return_mean", std::to_string(outcome.return_mean));
    RecordProperty(folder + "_wall_seconds", std::to_string(outcome.wall_seconds));
    RecordProperty(folder + "_last_validation_success", std::to_string(outcome.last_success_ratio));
    return outcome;
  }
};

TEST_F(PlanarLearningLong, PpoAndPpoMpcLearnWithinTheirTrainingLength) {
  for (const char* name : {"planar_lab", "planar_lab_mpc"}) {
    const Outcome untrained = Train(name, 2048, std::string(name) + "_one_iteration");
    const Outcome trained = Train(name, 0, std::string(name) + "_trained");
    EXPECT_GT(trained.return_mean, untrained.return_mean + 5000.0) << name;
    if (std::string(name) == "planar_lab_mpc") {
      EXPECT_GE(trained.last_success_ratio, 0.8);
    }
  }
}

}  // namespace
}  // namespace sloshdock::rl
