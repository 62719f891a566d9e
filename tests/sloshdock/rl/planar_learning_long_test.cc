// The planar lab tasks at their real training length (label "long", `scripts/test --long`;
// issue 8, acceptance 5): PPO and PPO-MPC with configs/rl/ppo_planar_lab.yaml (1 000 000 steps)
// must beat the one-iteration policy on the same 20 evaluation seeds by at least the CI check's
// margin, and record their wall time and last validation success ratio (issue 9's budget is 30
// minutes per planar policy; no timing is asserted).
#include <gtest/gtest.h>

#include "sloshdock/rl/args_fields.h"
#include "sloshdock/rl/policy.h"
#include "sloshdock/rl/train.h"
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
  }
}

}  // namespace
}  // namespace sloshdock::rl
