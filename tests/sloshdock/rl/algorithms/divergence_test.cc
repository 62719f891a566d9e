// A run whose losses stop being finite ends with a clear error instead of writing NaN into the
// networks (docs/design.md rule 4: a NaN never propagates silently). The task pays a reward near the
// float limit, so the Bellman targets and value errors overflow within the first updates.
#include <gtest/gtest.h>

#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/rl/algorithms/train.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

using train_test::RunFolderTest;

class OverflowingRewardTask : public tasks::Task {
 public:
  OverflowingRewardTask() {
    observation_space_.low = Eigen::VectorXd::Constant(1, -1.0);
    observation_space_.high = Eigen::VectorXd::Constant(1, 1.0);
    action_space_ = observation_space_;
  }
  std::string name() const override { return "overflow"; }
  const tasks::BoxSpace& observation_space() const override { return observation_space_; }
  const tasks::BoxSpace& action_space() const override { return action_space_; }
  const std::vector<std::string>& info_names() const override { return info_names_; }
  int max_episode_steps() const override { return 50; }
  void Reset(std::optional<std::uint64_t>, Eigen::Ref<Eigen::VectorXd> observation) override {
    steps_ = 0;
    observation[0] = 0.5;
  }
  tasks::StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                          Eigen::Ref<Eigen::VectorXd> observation,
                          Eigen::Ref<Eigen::VectorXd>) override {
    ++steps_;
    observation[0] = action[0];
    tasks::StepOutcome outcome;
    outcome.reward = 3.0e38 * (1.0 + action[0] * action[0]);
    outcome.truncated = steps_ >= 50;
    return outcome;
  }
  std::string SaveState() const override { return std::to_string(steps_); }
  void LoadState(const std::string& state) override { steps_ = std::stoi(state); }
  std::unique_ptr<tasks::Task> Clone() const override {
    return std::make_unique<OverflowingRewardTask>(*this);
  }

 private:
  tasks::BoxSpace observation_space_, action_space_;
  std::vector<std::string> info_names_;
  int steps_ = 0;
};

class Divergence : public RunFolderTest {};

TEST_F(Divergence, SacStopsWithAMessageNamingTheLoss) {
  SacArgs args;
  args.total_steps = 400;
  args.learning_starts = 100;
  args.batch_size = 32;
  args.actor_hidden = args.critic_hidden = {16};
  args.normalize_observations = false;
  args.final_eval_episodes = 0;
  const RunOptions options = train_test::QuietOptions(Folder("sac"));
  try {
    TrainSac(args, OverflowingRewardTask(), options);
    FAIL() << "the run did not stop";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("sac diverged at step"), std::string::npos) << message;
    EXPECT_NE(message.find("critic loss"), std::string::npos) << message;
  }
}

TEST_F(Divergence, PpoStopsWithAMessageNamingTheGradient) {
  PpoArgs args;
  args.total_steps = 512;
  args.num_envs = 2;
  args.num_threads = 1;
  args.rollout_steps = 128;
  args.minibatch_size = 64;
  args.target_kl = 0;
  args.actor_hidden = args.critic_hidden = {16};
  args.final_eval_episodes = 0;
  const RunOptions options = train_test::QuietOptions(Folder("ppo"));
  try {
    TrainPpo(args, OverflowingRewardTask(), options);
    FAIL() << "the run did not stop";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("ppo diverged at step"), std::string::npos) << message;
    EXPECT_NE(message.find("gradient norm"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace sloshdock::rl
