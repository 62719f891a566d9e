// Pendulum-v1: single steps against Gymnasium's formulas worked by hand, the angle wrap, the
// time limit, seeding, the physics of the semi-implicit Euler scheme (discrete frequency,
// bounded energy) and exact save/restore.
#include "sloshdock/tasks/pendulum_task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"

namespace sloshdock::tasks {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = 3.14159265358979323846;

// Steps `task` once with torque `u` and returns the outcome, observation and info.
struct StepResult {
  StepOutcome outcome;
  Eigen::VectorXd observation = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd info = Eigen::VectorXd::Zero(3);
};
StepResult StepOnce(PendulumTask& task, double u) {
  StepResult result;
  result.outcome = task.Step(Eigen::VectorXd::Constant(1, u), result.observation, result.info);
  return result;
}

TEST(NormalizeAngle, MatchesPythonModuloWrap) {
  // Values of ((x + pi) % (2 pi)) - pi as Python prints them.
  EXPECT_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_EQ(NormalizeAngle(1.0), 1.0);
  EXPECT_EQ(NormalizeAngle(-1.0), -1.0);
  EXPECT_EQ(NormalizeAngle(kPi), -kPi);
  EXPECT_EQ(NormalizeAngle(-kPi), -kPi);
  EXPECT_DOUBLE_EQ(NormalizeAngle(1.5 * kPi), -1.5707963267948966);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-1.5 * kPi), 1.5707963267948966);
  EXPECT_DOUBLE_EQ(NormalizeAngle(7.0), 0.7168146928204138);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-7.0), -0.7168146928204138);
  EXPECT_DOUBLE_EQ(NormalizeAngle(100.0), -0.5309649148733762);
  EXPECT_EQ(NormalizeAngle(2.0 * kPi), 0.0);
  EXPECT_EQ(NormalizeAngle(-2.0 * kPi), 0.0);
}

TEST(PendulumTask, SpacesAndInfoNamesAreGymnasiums) {
  const PendulumTask task;
  EXPECT_EQ(task.name(), "pendulum");
  EXPECT_EQ(task.observation_space().dim(), 3);
  EXPECT_EQ(task.observation_space().low, Eigen::Vector3d(-1.0, -1.0, -8.0));
  EXPECT_EQ(task.observation_space().high, Eigen::Vector3d(1.0, 1.0, 8.0));
  ASSERT_EQ(task.action_space().dim(), 1);
  EXPECT_EQ(task.action_space().low[0], -2.0);
  EXPECT_EQ(task.action_space().high[0], 2.0);
  EXPECT_EQ(task.info_names(), (std::vector<std::string>{"angle", "rate", "torque"}));
  EXPECT_EQ(task.max_episode_steps(), 200);
}

TEST(PendulumTask, OneStepMatchesTheFormulasWorkedByHand) {
  // th = 0.5, thdot = -1.5, u = 3 clipped to 2:
  // cost = 0.25 + 0.1 * 2.25 + 0.001 * 4 = 0.479,
  // thdot' = -1.5 + (15 sin 0.5 + 3 * 2) * 0.05 = -0.8404308460468477, th' = 0.5 + thdot' 0.05.
  PendulumTask task;
  task.SetState(0.5, -1.5);
  const StepResult r = StepOnce(task, 3.0);
  EXPECT_DOUBLE_EQ(r.outcome.reward, -0.479);
  EXPECT_DOUBLE_EQ(task.rate(), -0.8404308460468477);
  EXPECT_DOUBLE_EQ(task.angle(), 0.4579784576976576);
  EXPECT_DOUBLE_EQ(r.observation[0], 0.896948125874181);
  EXPECT_DOUBLE_EQ(r.observation[1], 0.4421357930441668);
  EXPECT_DOUBLE_EQ(r.observation[2], -0.8404308460468477);
  EXPECT_DOUBLE_EQ(r.info[0], 0.4579784576976576);
  EXPECT_DOUBLE_EQ(r.info[1], -0.8404308460468477);
  EXPECT_EQ(r.info[2], 2.0);
  EXPECT_FALSE(r.outcome.terminated);
  EXPECT_FALSE(r.outcome.truncated);
  EXPECT_EQ(task.elapsed_steps(), 1);
}

TEST(PendulumTask, SpeedIsClippedAndTheClippedSpeedMovesTheAngle) {
  // th = 1, thdot = 7.9, u = 2: thdot' = 7.9 + (15 sin 1 + 6) 0.05 = 8.83 -> 8, th' = 1.4;
  // cost = 1 + 0.1 * 62.41 + 0.004 = 7.245.
  PendulumTask task;
  task.SetState(1.0, 7.9);
  StepResult r = StepOnce(task, 2.0);
  EXPECT_DOUBLE_EQ(r.outcome.reward, -7.245);
  EXPECT_EQ(task.rate(), 8.0);
  EXPECT_DOUBLE_EQ(task.angle(), 1.4);

  // Mirror image with a negative torque beyond the limit: thdot' -> -8, th' = -2.4.
  task.SetState(-2.0, -7.9);
  r = StepOnce(task, -5.0);
  EXPECT_DOUBLE_EQ(r.outcome.reward, -10.245);
  EXPECT_EQ(task.rate(), -8.0);
  EXPECT_DOUBLE_EQ(task.angle(), -2.4);
  EXPECT_EQ(r.info[2], -2.0);
}

TEST(PendulumTask, CostUsesTheWrappedAngleButTheStateIsNotWrapped) {
  // th = 4 (wraps to 4 - 2 pi), thdot = 0.3, u = 0.5:
  // cost = (4 - 2 pi)^2 + 0.009 + 0.00025 = 5.222185146920742.
  PendulumTask task;
  task.SetState(4.0, 0.3);
  const StepResult r = StepOnce(task, 0.5);
  EXPECT_DOUBLE_EQ(r.outcome.reward, -5.222185146920742);
  EXPECT_DOUBLE_EQ(task.rate(), -0.19260187148094615);
  EXPECT_DOUBLE_EQ(task.angle(), 3.990369906425953);  // > pi: stored unwrapped
  EXPECT_DOUBLE_EQ(r.info[0], -2.292815400753634);    // the info angle is wrapped
  EXPECT_DOUBLE_EQ(r.observation[0], -0.6609012782668625);
  EXPECT_DOUBLE_EQ(r.observation[1], -0.7504728511979811);
}

TEST(PendulumTask, NanActionThrowsAndLeavesTheStateAlone) {
  PendulumTask task;
  task.SetState(0.3, 0.2);
  EXPECT_THAT([&] { StepOnce(task, std::nan("")); },
              ThrowsMessage<InputError>("action[0] of task 'pendulum' is NaN"));
  EXPECT_EQ(task.angle(), 0.3);
  EXPECT_EQ(task.rate(), 0.2);
  EXPECT_EQ(task.elapsed_steps(), 0);
}

TEST(PendulumTask, TruncatesExactlyAtTheTimeLimitAndNeverTerminates) {
  PendulumTask task;
  Eigen::VectorXd observation(3);
  task.Reset(3, observation);
  for (int step = 1; step <= 250; ++step) {
    const StepResult r = StepOnce(task, 1.0);
    EXPECT_FALSE(r.outcome.terminated) << "step " << step;
    EXPECT_EQ(r.outcome.truncated, step >= 200) << "step " << step;
  }
  // A shorter limit from the spec.
  PendulumSpec spec;
  spec.max_episode_steps = 3;
  PendulumTask short_task(spec);
  short_task.Reset(3, observation);
  EXPECT_FALSE(StepOnce(short_task, 0.0).outcome.truncated);
  EXPECT_FALSE(StepOnce(short_task, 0.0).outcome.truncated);
  EXPECT_TRUE(StepOnce(short_task, 0.0).outcome.truncated);
  // Reset starts the count again.
  short_task.Reset(std::nullopt, observation);
  EXPECT_EQ(short_task.elapsed_steps(), 0);
  EXPECT_FALSE(StepOnce(short_task, 0.0).outcome.truncated);
}

TEST(PendulumTask, ResetDrawsAngleThenRateFromTheSeededGenerator) {
  PendulumTask task;
  Eigen::VectorXd observation(3);
  task.Reset(42, observation);
  Rng reference(42);
  const double angle = reference.Uniform(-kPi, kPi);
  const double rate = reference.Uniform(-1.0, 1.0);
  EXPECT_EQ(task.angle(), angle);
  EXPECT_EQ(task.rate(), rate);
  EXPECT_EQ(observation, Eigen::Vector3d(std::cos(angle), std::sin(angle), rate));
}

TEST(PendulumTask, SeedsReproduceAndDifferAndUnseededResetContinues) {
  PendulumTask a, b;
  Eigen::VectorXd obs_a(3), obs_b(3);
  // Same seed, same state; different seed, different state.
  a.Reset(7, obs_a);
  b.Reset(7, obs_b);
  EXPECT_EQ(obs_a, obs_b);
  b.Reset(8, obs_b);
  EXPECT_NE(obs_a, obs_b);

  // Without a seed the stream continues: a new state, the same for both tasks.
  a.Reset(7, obs_a);
  const Eigen::VectorXd first = obs_a;
  a.Reset(std::nullopt, obs_a);
  EXPECT_NE(obs_a, first);
  b.Reset(7, obs_b);
  b.Reset(std::nullopt, obs_b);
  EXPECT_EQ(obs_a, obs_b);

  // Many resets stay inside the documented ranges.
  for (int k = 0; k < 1000; ++k) {
    a.Reset(std::nullopt, obs_a);
    EXPECT_GE(a.angle(), -kPi);
    EXPECT_LT(a.angle(), kPi);
    EXPECT_GE(a.rate(), -1.0);
    EXPECT_LT(a.rate(), 1.0);
  }
}

TEST(PendulumTask, ObservationsStayInTheObservationSpace) {
  PendulumTask task;
  Eigen::VectorXd observation(3), info(3);
  task.Reset(5, observation);
  Rng actions(9);
  const BoxSpace& space = task.observation_space();
  for (int step = 0; step < 200; ++step) {
    task.Step(Eigen::VectorXd::Constant(1, actions.Uniform(-3.0, 3.0)), observation, info);
    EXPECT_TRUE((observation.array() >= space.low.array()).all()) << observation.transpose();
    EXPECT_TRUE((observation.array() <= space.high.array()).all()) << observation.transpose();
  }
}

// Small oscillation about the hanging equilibrium th = pi with u = 0. Semi-implicit Euler on
// x'' = -w0^2 x (w0^2 = 3 g / (2 l)) has the discrete frequency 2 - 2 cos(w_d dt) = w0^2 dt^2
// and a conserved modified energy, so the period is 2 pi / w_d (not 2 pi / w0) and the
// amplitude neither grows nor decays.
TEST(PendulumTask, SmallOscillationHasTheSymplecticEulerPeriodAndConstantAmplitude) {
  const PendulumSpec spec;
  const double w0 = std::sqrt(3.0 * spec.gravity / (2.0 * spec.length));
  const double w_d = std::acos(1.0 - 0.5 * w0 * w0 * spec.dt * spec.dt) / spec.dt;
  const double expected_period = 2.0 * kPi / w_d;
  // The discrete period differs from the continuous one by 0.16 %, far more than the tolerance.
  ASSERT_GT(std::abs(2.0 * kPi / w0 - expected_period) / expected_period, 1e-3);

  PendulumTask task(spec);
  const double amplitude = 1e-3;
  task.SetState(kPi + amplitude, 0.0);
  const int steps = 10000;
  std::vector<double> crossings;  // times [s] of sign changes of x = th - pi
  double previous = amplitude;
  double early_peak = 0.0, late_peak = 0.0;
  StepResult r;
  for (int n = 1; n <= steps; ++n) {
    r.outcome = task.Step(Eigen::VectorXd::Zero(1), r.observation, r.info);
    const double x = task.angle() - kPi;
    // Zero crossings by linear interpolation between samples.
    if ((previous < 0.0) != (x < 0.0)) {
      const double fraction = previous / (previous - x);
      crossings.push_back((n - 1 + fraction) * spec.dt);
    }
    previous = x;
    if (n <= 1000) early_peak = std::max(early_peak, std::abs(x));
    if (n > steps - 1000) late_peak = std::max(late_peak, std::abs(x));
  }

  // Period from the first and last crossing: two crossings per period.
  ASSERT_GT(crossings.size(), 600u);
  const double half_periods = static_cast<double>(crossings.size() - 1);
  const double measured_period = 2.0 * (crossings.back() - crossings.front()) / half_periods;
  EXPECT_NEAR(measured_period / expected_period, 1.0, 1e-4);

  // The amplitude after 10 000 steps equals the one at the start.
  EXPECT_NEAR(early_peak / amplitude, 1.0, 2e-2);
  EXPECT_NEAR(late_peak / early_peak, 1.0, 1e-3);
}

TEST(PendulumTask, SaveAndLoadContinueBitIdentically) {
  PendulumTask original;
  Eigen::VectorXd observation(3), info(3);
  original.Reset(11, observation);
  Rng actions(4);
  for (int step = 0; step < 37; ++step) {
    original.Step(Eigen::VectorXd::Constant(1, actions.Uniform(-2.0, 2.0)), observation, info);
  }
  const std::string state = original.SaveState();
  EXPECT_EQ(state.rfind("pendulum-v1-state ", 0), 0u);

  // Restore into a task with a different history, then run both on the same actions.
  PendulumTask restored;
  restored.Reset(999, observation);
  restored.LoadState(state);
  EXPECT_EQ(restored.elapsed_steps(), 37);
  Eigen::VectorXd obs_a(3), obs_b(3), info_a(3), info_b(3);
  for (int step = 0; step < 400; ++step) {
    const Eigen::VectorXd action = Eigen::VectorXd::Constant(1, actions.Uniform(-2.0, 2.0));
    const StepOutcome a = original.Step(action, obs_a, info_a);
    const StepOutcome b = restored.Step(action, obs_b, info_b);
    ASSERT_EQ(obs_a, obs_b) << "step " << step;
    ASSERT_EQ(info_a, info_b);
    ASSERT_EQ(a.reward, b.reward);
    ASSERT_EQ(a.truncated, b.truncated);
    // The generator was restored too: unseeded resets draw the same states.
    if (a.truncated) {
      original.Reset(std::nullopt, obs_a);
      restored.Reset(std::nullopt, obs_b);
      ASSERT_EQ(obs_a, obs_b);
    }
  }
  EXPECT_EQ(original.SaveState(), restored.SaveState());
}

TEST(PendulumTask, LoadStateRejectsOtherStrings) {
  PendulumTask task;
  Eigen::VectorXd observation(3);
  task.Reset(1, observation);
  const std::string good = task.SaveState();
  const std::size_t angle_start = good.find(' ') + 1;
  const std::size_t angle_end = good.find(' ', angle_start);
  std::string bad_angle = good;
  bad_angle.replace(angle_start, angle_end - angle_start, "zz");
  std::string nan_angle = good;
  nan_angle.replace(angle_start, angle_end - angle_start, "7ff8000000000000");
  std::string other_tag = good;
  other_tag.replace(0, std::string("pendulum-v1-state").size(), "pendulum-v2-state");
  std::string negative_steps = good;
  const std::size_t steps_start = good.find(' ', angle_end + 1) + 1;
  negative_steps.insert(steps_start, "-");

  // Each corrupt string throws and leaves the task as it was.
  const double angle = task.angle();
  for (const std::string& bad :
       {std::string(), std::string("garbage"), std::string("pendulum-v1-state"),
        good.substr(0, angle_end), bad_angle, nan_angle, other_tag, negative_steps,
        good.substr(0, steps_start) + "12 not-a-generator"}) {
    EXPECT_THROW(task.LoadState(bad), InputError) << bad.substr(0, 60);
    EXPECT_EQ(task.angle(), angle);
  }
  EXPECT_NO_THROW(task.LoadState(good));
}

TEST(PendulumTask, CloneIsAnIndependentCopy) {
  PendulumTask task;
  Eigen::VectorXd observation(3), info(3);
  task.Reset(21, observation);
  task.Step(Eigen::VectorXd::Constant(1, 0.7), observation, info);
  const std::unique_ptr<Task> clone = task.Clone();
  EXPECT_EQ(clone->SaveState(), task.SaveState());

  // Stepping the clone does not move the original; equal steps give equal results.
  Eigen::VectorXd clone_obs(3);
  clone->Step(Eigen::VectorXd::Constant(1, -1.0), clone_obs, info);
  EXPECT_NE(clone->SaveState(), task.SaveState());
  task.Step(Eigen::VectorXd::Constant(1, -1.0), observation, info);
  EXPECT_EQ(clone_obs, observation);
}

TEST(PendulumTask, SpecIsValidated) {
  PendulumSpec spec;
  spec.dt = 0.0;
  EXPECT_THAT([&] { PendulumTask task(spec); },
              ThrowsMessage<InputError>(HasSubstr("'pendulum.dt' = 0")));
  spec = PendulumSpec();
  spec.mass = -1.0;
  EXPECT_THAT([&] { PendulumTask task(spec); },
              ThrowsMessage<InputError>(HasSubstr("'pendulum.mass' = -1")));
  spec = PendulumSpec();
  spec.max_torque = std::nan("");
  EXPECT_THAT([&] { PendulumTask task(spec); },
              ThrowsMessage<InputError>(HasSubstr("'pendulum.max_torque' = nan")));
  spec = PendulumSpec();
  spec.max_episode_steps = 0;
  EXPECT_THAT([&] { PendulumTask task(spec); },
              ThrowsMessage<InputError>(HasSubstr("'pendulum.max_episode_steps' = 0")));
  PendulumTask task;
  EXPECT_THROW(task.SetState(std::nan(""), 0.0), InputError);
}

}  // namespace
}  // namespace sloshdock::tasks
