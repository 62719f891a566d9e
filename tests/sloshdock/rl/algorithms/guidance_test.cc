// MPC guidance of SAC (sac_args.h: guide_warmup, guide_noise, guide_bc_weight,
// guide_pretrain_updates) and PPO (ppo_args.h: guide_pretrain_steps, guide_pretrain_epochs,
// guide_noise, guide_bc_weight) on a task with a known answer: GuideEchoTask shows a random
// target action g in its observation, names it as its guide, and pays -||a - g||^2. SAC's
// warm-up flies the guide exactly (zero noise: every warm-up return is exactly 0, where uniform
// actions lose); the cloning pre-training of either leaves the actor at the guide, where the
// same budget without it does not; a task without a guide is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/ppo_args.h"
#include "sloshdock/rl/algorithms/sac_args.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "sloshdock/tasks/task.h"
#include "train_test_util.h"

namespace sloshdock::rl {
namespace {

using ::testing::HasSubstr;
using train_test::QuietOptions;
using train_test::RunFolderTest;

// Observation [c, g0, g1]: a constant 1 and the target g, uniform in [-0.8, 0.8]^2 and drawn
// afresh every step; guide_action_offset 1. Action in [-2, 2]^2 (bounds other than [-1, 1], so
// that the guide's mapping to the squashed actions is exercised). Reward -||a - g||^2;
// episodes of 50 steps, truncated.
class GuideEchoTask : public tasks::Task {
 public:
  GuideEchoTask() : rng_(1) {
    observation_space_.low = Eigen::Vector3d::Constant(-1.0);
    observation_space_.high = Eigen::Vector3d::Constant(1.0);
    action_space_.low = Eigen::Vector2d::Constant(-2.0);
    action_space_.high = Eigen::Vector2d::Constant(2.0);
  }
  std::string name() const override { return "guide_echo"; }
  const tasks::BoxSpace& observation_space() const override { return observation_space_; }
  const tasks::BoxSpace& action_space() const override { return action_space_; }
  const std::vector<std::string>& info_names() const override { return info_names_; }
  int max_episode_steps() const override { return 50; }
  int guide_action_offset() const override { return 1; }

  void Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) override {
    if (seed) rng_ = Rng(*seed);
    step_ = 0;
    Draw();
    Write(observation);
  }
  tasks::StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                          Eigen::Ref<Eigen::VectorXd> observation,
                          Eigen::Ref<Eigen::VectorXd>) override {
    tasks::StepOutcome outcome;
    outcome.reward = -(action.cwiseMax(-2.0).cwiseMin(2.0) - target_).squaredNorm();
    outcome.truncated = ++step_ >= max_episode_steps();
    Draw();
    Write(observation);
    return outcome;
  }
  std::string SaveState() const override {
    std::ostringstream out;
    out.precision(17);
    out << step_ << ' ' << target_[0] << ' ' << target_[1] << '\n' << rng_.SaveState();
    return out.str();
  }
  void LoadState(const std::string& state) override {
    std::istringstream in(state);
    in >> step_ >> target_[0] >> target_[1];
    in.get();
    std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    rng_.LoadState(rest);
  }
  std::unique_ptr<tasks::Task> Clone() const override {
    return std::make_unique<GuideEchoTask>(*this);
  }

 private:
  void Draw() { target_ = {rng_.Uniform(-0.8, 0.8), rng_.Uniform(-0.8, 0.8)}; }
  void Write(Eigen::Ref<Eigen::VectorXd> observation) const {
    observation << 1.0, target_[0], target_[1];
  }

  tasks::BoxSpace observation_space_, action_space_;
  std::vector<std::string> info_names_;
  Rng rng_;
  int step_ = 0;
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();
};

SacArgs GuidedArgs() {
  SacArgs args = train_test::SmallSacArgs();
  args.total_steps = 200;
  args.learning_starts = 200;
  args.log_every = 50;
  args.checkpoint_every = 200;
  args.final_eval_episodes = 0;
  args.guide_warmup = true;
  args.guide_noise = 0.0;
  return args;
}

// RMS over 200 random observations of the deterministic action's distance to the guide.
double RmsDistanceToGuide(const std::string& policy_path) {
  const Policy policy = Policy::Load(policy_path);
  Rng rng(99);
  double sum = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d observation(1.0, rng.Uniform(-0.8, 0.8), rng.Uniform(-0.8, 0.8));
    Eigen::VectorXd action(2);
    policy.Act(observation, action);
    sum += (action - observation.tail<2>()).squaredNorm() / 2.0;
  }
  return std::sqrt(sum / 200.0);
}

class GuidanceTest : public RunFolderTest {};

TEST_F(GuidanceTest, SacWarmUpFliesTheGuideActionWhereUniformActionsLose) {
  const SacArgs guided = GuidedArgs();
  const TrainSummary with_guide = TrainSac(guided, GuideEchoTask(), QuietOptions(Folder("guided")));
  ASSERT_EQ(with_guide.episodes, 4);
  EXPECT_NEAR(with_guide.recent_return_mean, 0.0, 1e-9);

  SacArgs uniform = guided;
  uniform.guide_warmup = false;
  const TrainSummary without = TrainSac(uniform, GuideEchoTask(), QuietOptions(Folder("uniform")));
  ASSERT_EQ(without.episodes, 4);
  // E||a - g||^2 for a uniform in [-2, 2]^2: 2 (4/3 + 0.64/3) per step = 3.1, over 50 steps.
  EXPECT_LT(without.recent_return_mean, -100.0);
}

TEST_F(GuidanceTest, SacCloningPretrainingLeavesTheActorAtTheGuide) {
  SacArgs args = GuidedArgs();  // the pre-training runs at the last step
  args.guide_noise = 0.1;
  args.guide_bc_weight = 1.0;
  args.guide_pretrain_updates = 1500;
  const std::string folder = Folder("pretrained");
  TrainSac(args, GuideEchoTask(), QuietOptions(folder));

  // The actor's RMS distance to the guide; an untrained actor (~0) misses by the guide's
  // own RMS, 0.8 / sqrt(3) = 0.46.
  EXPECT_LT(RmsDistanceToGuide(folder + "/policy.pt"), 0.05);

  // Without cloning and pre-training the same budget does not get there.
  args.guide_bc_weight = 0.0;
  args.guide_pretrain_updates = 0;
  const std::string plain = Folder("plain");
  TrainSac(args, GuideEchoTask(), QuietOptions(plain));
  EXPECT_GT(RmsDistanceToGuide(plain + "/policy.pt"), 0.2);
}

TEST_F(GuidanceTest, ATaskWithoutAGuideIsRefusedByName) {
  SacArgs args = GuidedArgs();
  try {
    TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("pendulum")));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("guide_warmup"));
    EXPECT_THAT(e.what(), HasSubstr("pendulum"));
  }
  args.guide_warmup = false;
  args.guide_bc_weight = 0.5;
  EXPECT_THROW(TrainSac(args, tasks::PendulumTask(), QuietOptions(Folder("pendulum2"))),
               InputError);
  PpoArgs ppo = train_test::SmallPpoArgs();
  ppo.guide_pretrain_steps = 100;
  try {
    TrainPpo(ppo, tasks::PendulumTask(), QuietOptions(Folder("pendulum3")));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("guide_pretrain_steps"));
    EXPECT_THAT(e.what(), HasSubstr("pendulum"));
  }
}

TEST_F(GuidanceTest, PpoCloningPretrainingLeavesTheActorAtTheGuide) {
  PpoArgs args = train_test::SmallPpoArgs();
  args.total_steps = 256;  // one iteration after the pre-training
  args.final_eval_episodes = 0;
  args.target_kl = 0.0;
  args.log_std_init = -2.0;
  args.guide_pretrain_steps = 1000;
  args.guide_pretrain_epochs = 40;
  args.guide_bc_weight = 10.0;
  const std::string folder = Folder("ppo_pretrained");
  TrainPpo(args, GuideEchoTask(), QuietOptions(folder));
  EXPECT_LT(RmsDistanceToGuide(folder + "/policy.pt"), 0.05);
  const train_test::Csv csv = train_test::ReadCsv(folder + "/progress.csv");
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_LT(csv.rows[0][csv.Column("guide_loss")], 0.01);

  args.guide_pretrain_steps = 0;
  args.guide_bc_weight = 0.0;
  const std::string plain = Folder("ppo_plain");
  TrainPpo(args, GuideEchoTask(), QuietOptions(plain));
  EXPECT_GT(RmsDistanceToGuide(plain + "/policy.pt"), 0.2);
}

}  // namespace
}  // namespace sloshdock::rl
