// SAC's replay buffer on real vector envs: the stored next observation is the final
// observation for an episode that ended (never the reset observation that replaced it), only
// `terminated` is stored (a truncated transition keeps its bootstrap), the ring overwrites the
// oldest entries, sampling is uniform and in range, and the save/restore is exact.
#include "sloshdock/rl/buffers/replay_buffer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/types.h>

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/rl/io/checkpoint.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl {
namespace {

namespace fs = std::filesystem;

// A task that terminates at its third step, with an observation that says where it is:
// [steps taken, last action] while running and [-100, -100] right after a reset, so a stored
// reset observation cannot be mistaken for a final one. Time limit 10 (never reached).
class ThreeStepTask : public tasks::Task {
 public:
  ThreeStepTask() {
    observation_space_.low = Eigen::VectorXd::Constant(2, -1e9);
    observation_space_.high = Eigen::VectorXd::Constant(2, 1e9);
    action_space_.low = Eigen::VectorXd::Constant(1, -1.0);
    action_space_.high = Eigen::VectorXd::Constant(1, 1.0);
  }
  std::string name() const override { return "three_step"; }
  const tasks::BoxSpace& observation_space() const override { return observation_space_; }
  const tasks::BoxSpace& action_space() const override { return action_space_; }
  const std::vector<std::string>& info_names() const override { return info_names_; }
  int max_episode_steps() const override { return 10; }
  void Reset(std::optional<std::uint64_t>, Eigen::Ref<Eigen::VectorXd> observation) override {
    steps_ = 0;
    observation << -100.0, -100.0;
  }
  tasks::StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                          Eigen::Ref<Eigen::VectorXd> observation,
                          Eigen::Ref<Eigen::VectorXd>) override {
    ++steps_;
    observation << static_cast<double>(steps_), action[0];
    tasks::StepOutcome outcome;
    outcome.reward = static_cast<double>(steps_);
    outcome.terminated = steps_ == 3;
    outcome.truncated = steps_ >= 10;
    return outcome;
  }
  std::string SaveState() const override { return std::to_string(steps_); }
  void LoadState(const std::string& state) override { steps_ = std::stoi(state); }
  std::unique_ptr<tasks::Task> Clone() const override {
    return std::make_unique<ThreeStepTask>(*this);
  }

 private:
  tasks::BoxSpace observation_space_, action_space_;
  std::vector<std::string> info_names_;
  int steps_ = 0;
};

// Float copies of the stored rows, for exact comparisons with the env's doubles.
float At(const torch::Tensor& t, std::int64_t row, std::int64_t col) {
  return t[row][col].item<float>();
}

TEST(ReplayBufferTest, PendulumTruncationStoresTheFinalObservationAndNoTermination) {
  tasks::PendulumTask pendulum;
  tasks::VectorEnv env(pendulum, 2, 1, 7);
  env.Reset();
  ReplayBuffer buffer(1000, 3, 1);
  Rng rng(3);
  tasks::RowMatrix actions(2, 1);
  int truncations = 0;
  for (int step = 1; step <= 201; ++step) {
    const tasks::RowMatrix before = env.observations();
    for (int n = 0; n < 2; ++n) actions(n, 0) = rng.Uniform(-1.0, 1.0);
    env.Step(2.0 * actions);
    buffer.AddVectorStep(before, actions, env);
    for (int n = 0; n < 2; ++n) {
      const std::int64_t row = buffer.size() - 2 + n;
      // The observation the action was taken in, the action and the reward.
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(At(buffer.observations(), row, i), static_cast<float>(before(n, i)));
      }
      ASSERT_EQ(At(buffer.actions(), row, 0), static_cast<float>(actions(n, 0)));
      ASSERT_EQ(At(buffer.rewards(), row, 0), static_cast<float>(env.rewards()[n]));
      // Pendulum never terminates.
      ASSERT_EQ(At(buffer.terminated(), row, 0), 0.0f) << "step " << step;
      if (step == 200) {
        // The time limit: the env has already reset the copy, the buffer must hold the final
        // observation of the cut episode.
        ASSERT_TRUE(env.truncated()[n]);
        ++truncations;
        bool differs_from_reset = false;
        for (int i = 0; i < 3; ++i) {
          EXPECT_EQ(At(buffer.next_observations(), row, i),
                    static_cast<float>(env.final_observations()(n, i)));
          differs_from_reset |= env.final_observations()(n, i) != env.observations()(n, i);
        }
        EXPECT_TRUE(differs_from_reset);
      } else {
        ASSERT_FALSE(env.truncated()[n]) << "step " << step;
        for (int i = 0; i < 3; ++i) {
          ASSERT_EQ(At(buffer.next_observations(), row, i),
                    static_cast<float>(env.observations()(n, i)))
              << "step " << step;
        }
      }
    }
  }
  EXPECT_EQ(truncations, 2);
  EXPECT_EQ(buffer.size(), 402);
}

TEST(ReplayBufferTest, TerminatedTransitionIsStoredWithItsFlagAndFinalObservation) {
  ThreeStepTask task;
  tasks::VectorEnv env(task, 1, 1, 0);
  env.Reset();
  ReplayBuffer buffer(16, 2, 1);
  tasks::RowMatrix action(1, 1);
  for (int step = 1; step <= 7; ++step) {
    const tasks::RowMatrix before = env.observations();
    action(0, 0) = 0.1 * step;
    env.Step(action);
    buffer.AddVectorStep(before, action, env);
  }
  ASSERT_EQ(buffer.size(), 7);
  // Episodes: steps 1-3 (terminated at 3), 4-6 (terminated at 6), 7.
  const float expected_terminated[] = {0, 0, 1, 0, 0, 1, 0};
  const float expected_counter[] = {1, 2, 3, 1, 2, 3, 1};
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(At(buffer.terminated(), k, 0), expected_terminated[k]) << "transition " << k;
    // s' is the observation the action led to: [counter, action], also at a termination
    // (where the env's current observation is already the reset one, [-100, -100]).
    EXPECT_EQ(At(buffer.next_observations(), k, 0), expected_counter[k]) << "transition " << k;
    EXPECT_EQ(At(buffer.next_observations(), k, 1), static_cast<float>(0.1 * (k + 1)));
    EXPECT_EQ(At(buffer.rewards(), k, 0), expected_counter[k]);
  }
  // The transition after a termination starts from the reset observation.
  EXPECT_EQ(At(buffer.observations(), 3, 0), -100.0f);
  EXPECT_EQ(At(buffer.observations(), 0, 0), -100.0f);
  EXPECT_EQ(At(buffer.observations(), 1, 0), 1.0f);
}

TEST(ReplayBufferTest, RingOverwritesTheOldestTransition) {
  ReplayBuffer buffer(3, 1, 1);
  for (int k = 0; k < 5; ++k) {
    const double s = k, s_next = k + 0.5;
    const float a = static_cast<float>(-k);
    buffer.Add(&s, &a, 10.0 * k, &s_next, k == 4);
  }
  EXPECT_EQ(buffer.size(), 3);
  // Slots: k = 3 went to slot 0, k = 4 to slot 1, slot 2 still holds k = 2.
  EXPECT_EQ(At(buffer.observations(), 0, 0), 3.0f);
  EXPECT_EQ(At(buffer.observations(), 1, 0), 4.0f);
  EXPECT_EQ(At(buffer.observations(), 2, 0), 2.0f);
  EXPECT_EQ(At(buffer.rewards(), 1, 0), 40.0f);
  EXPECT_EQ(At(buffer.terminated(), 1, 0), 1.0f);
  EXPECT_EQ(At(buffer.terminated(), 0, 0), 0.0f);
}

TEST(ReplayBufferTest, SampledIndicesAreInRangeAndUniform) {
  ReplayBuffer buffer(100, 1, 1);
  for (int k = 0; k < 10; ++k) {
    const double s = k;
    const float a = 0.0f;
    buffer.Add(&s, &a, 0.0, &s, false);
  }
  Rng rng(9);
  torch::Tensor indices = torch::zeros({20000}, torch::kInt64);
  buffer.SampleIndices(rng, indices);
  std::vector<int> counts(10, 0);
  for (std::int64_t i = 0; i < indices.numel(); ++i) {
    const std::int64_t k = indices[i].item<std::int64_t>();
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 10);  // only the filled part
    ++counts[k];
  }
  // Each count is binomial(20000, 0.1): mean 2000, standard deviation 42; +-250 is 6 sigma.
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(counts[k], 2000, 250) << "index " << k;
}

TEST(ReplayBufferTest, SaveAndLoadRoundTripExactlyAndRejectOtherDimensions) {
  const fs::path dir = fs::temp_directory_path() /
                       ("sloshdock_replay_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "replay.pt").string();
  ReplayBuffer buffer(8, 2, 1);
  Rng rng(4);
  for (int k = 0; k < 11; ++k) {  // wraps: next = 3
    const double s[2] = {rng.Normal(), rng.Normal()}, s_next[2] = {rng.Normal(), rng.Normal()};
    const float a = static_cast<float>(rng.Uniform(-1, 1));
    buffer.Add(s, &a, rng.Normal(), s_next, rng.Uniform() < 0.5);
  }
  CheckpointWriter writer("sloshdock-checkpoint-v1");
  buffer.Save(writer);
  writer.Save(path);

  const CheckpointReader reader(path, "sloshdock-checkpoint-v1", "checkpoint");
  ReplayBuffer restored(8, 2, 1);
  restored.Load(reader);
  EXPECT_EQ(restored.size(), 8);
  EXPECT_TRUE(torch::equal(restored.observations(), buffer.observations()));
  EXPECT_TRUE(torch::equal(restored.actions(), buffer.actions()));
  EXPECT_TRUE(torch::equal(restored.rewards(), buffer.rewards()));
  EXPECT_TRUE(torch::equal(restored.next_observations(), buffer.next_observations()));
  EXPECT_TRUE(torch::equal(restored.terminated(), buffer.terminated()));
  // The write position came back too: the next Add overwrites slot 3 in both.
  const double s[2] = {42.0, 42.0};
  const float a = 0.5f;
  buffer.Add(s, &a, 1.0, s, false);
  restored.Add(s, &a, 1.0, s, false);
  EXPECT_TRUE(torch::equal(restored.observations(), buffer.observations()));
  EXPECT_EQ(At(restored.observations(), 3, 0), 42.0f);

  ReplayBuffer wider(8, 3, 1);
  EXPECT_THROW(wider.Load(reader), InputError);
  ReplayBuffer smaller(4, 2, 1);
  EXPECT_THROW(smaller.Load(reader), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sloshdock::rl
