// The C++ side of the Python bindings' bit-for-bit test (tests/python/test_envs.py): flies a
// task straight through the C++ task interface (tasks::MakeTask, Task::Reset / Step) with actions
// drawn from a seeded generator, and prints every action, observation, reward and end flag as
// exact hex floats. The Python test replays the printed actions through sloshdock.make() and
// requires the same observations, rewards and flags, bit for bit.
//
//   task_rollout_reference TASK SEED STEPS [TASK_CONFIG.yaml]
//
// Output lines: "reset <obs...>" after each reset (the first with SEED, later ones continuing the
// task's generator), then per step "step <action...> | <obs...> | <reward> <terminated>
// <truncated>". Actions are uniform in 1.2 x the action box about its centre (some entries
// outside it, which the task clips).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/tasks/task_registry.h"

namespace {

void PrintVector(const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) std::printf(" %a", v[i]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: task_rollout_reference TASK SEED STEPS [TASK_CONFIG.yaml]\n");
    return 2;
  }
  try {
    const std::string name = argv[1];
    const std::uint64_t seed = std::strtoull(argv[2], nullptr, 10);
    const int steps = std::atoi(argv[3]);
    const std::unique_ptr<sloshdock::tasks::Task> task =
        sloshdock::tasks::MakeTaskFromFile(name, argc == 5 ? argv[4] : "");
    const Eigen::VectorXd low = task->action_space().low, high = task->action_space().high;
    Eigen::VectorXd obs(task->observation_space().dim()), action(low.size());
    Eigen::VectorXd info(static_cast<Eigen::Index>(task->info_names().size()));
    sloshdock::Rng actions(seed + 1000);
    task->Reset(seed, obs);
    std::printf("reset");
    PrintVector(obs);
    std::printf("\n");
    for (int k = 0; k < steps; ++k) {
      for (Eigen::Index i = 0; i < action.size(); ++i) {
        action[i] = 0.5 * (low[i] + high[i]) + 0.6 * (high[i] - low[i]) * actions.Uniform(-1.0, 1.0);
      }
      const sloshdock::tasks::StepOutcome outcome = task->Step(action, obs, info);
      std::printf("step");
      PrintVector(action);
      std::printf(" |");
      PrintVector(obs);
      std::printf(" | %a %d %d\n", outcome.reward, outcome.terminated ? 1 : 0, outcome.truncated ? 1 : 0);
      if (outcome.terminated || outcome.truncated) {
        task->Reset(std::nullopt, obs);
        std::printf("reset");
        PrintVector(obs);
        std::printf("\n");
      }
    }
  } catch (const sloshdock::InputError& e) {
    std::fprintf(stderr, "task_rollout_reference: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
