// The planar lab tasks: configs and their validation, seeding, exact save/restore, no
// allocation in Step(), every reward term against a hand computation, the push schedule and
// success flags of test mode, and the RL-MPC reward for the MPC's own wrench.
#include "sloshdock/tasks/planar_lab_task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/tasks/task_registry.h"

// Counts calls of malloc while g_count_mallocs is set (for the no-allocation test). This test
// program's vector_env_test.cc already replaces operator new, so the count is taken one level
// lower (counting_malloc.h, installed here): every operator new of that replacement, and any
// direct malloc (Eigen's dynamic matrices), is counted.
#define SLOSHDOCK_DEFINE_COUNTING_MALLOC
#include "../counting_malloc.h"
using sloshdock::testing::g_count_mallocs;
using sloshdock::testing::g_mallocs;

namespace sloshdock::tasks {
namespace {

using dynamics::PlanarVector;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kDeg = M_PI / 180.0;

PlanarLabTaskSpec QuietSpec(PlanarLabMode mode) {
  PlanarLabTaskSpec spec;
  spec.mode = mode;
  spec.platform.actuation = dynamics::PlanarActuation::kIdeal;
  spec.platform.lab_effects.measurement_noise = false;
  spec.platform.lab_effects.actuation_delay = false;
  spec.platform.lab_effects.floor_slope = false;
  return spec;
}

// One recorded episode: observations, rewards, infos and ends, step by step.
struct Trace {
  std::vector<Eigen::VectorXd> observations, infos;
  std::vector<double> rewards;
  std::vector<int> ends;
};

// Steps `task` `steps` times with actions drawn from Rng(action_seed) (or stops at the end).
void RunSteps(Task* task, int steps, std::uint64_t action_seed, Trace* trace) {
  Rng actions(action_seed);
  Eigen::VectorXd observation(task->observation_space().dim());
  Eigen::VectorXd info(task->info_names().size());
  Eigen::VectorXd action(3);
  for (int i = 0; i < steps; ++i) {
    for (int j = 0; j < 3; ++j) action[j] = actions.Uniform(-1.2, 1.2);
    const StepOutcome outcome = task->Step(action, observation, info);
    trace->observations.push_back(observation);
    trace->infos.push_back(info);
    trace->rewards.push_back(outcome.reward);
    trace->ends.push_back(outcome.terminated * 2 + outcome.truncated);
    if (outcome.terminated || outcome.truncated) break;
  }
}

void ExpectSameTrace(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.rewards.size(), b.rewards.size());
  for (std::size_t i = 0; i < a.rewards.size(); ++i) {
    ASSERT_EQ(a.observations[i], b.observations[i]) << "step " << i;
    ASSERT_EQ(a.infos[i], b.infos[i]) << "step " << i;
    ASSERT_EQ(a.rewards[i], b.rewards[i]) << "step " << i;
    ASSERT_EQ(a.ends[i], b.ends[i]) << "step " << i;
  }
}

std::unique_ptr<Task> FromYaml(const std::string& name, const std::string& yaml) {
  const ConfigNode root = ConfigNode::Parse(yaml, "test");
  return MakeTask(name, &root);
}

TEST(PlanarLabTask, ShippedConfigsAreTheDefaultsAndEveryKeyIsRead) {
  for (const std::string& name : {std::string("planar_lab"), std::string("planar_lab_mpc")}) {
    const std::unique_ptr<Task> task = MakeTaskFromFile(
        name, std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/tasks/" + name + ".yaml");
    auto* planar = dynamic_cast<PlanarLabTask*>(task.get());
    ASSERT_NE(planar, nullptr);
    EXPECT_EQ(task->name(), name);
    const PlanarLabTaskSpec defaults = DefaultPlanarLabTaskSpec(name == "planar_lab_mpc");
    const PlanarLabTaskSpec& s = planar->spec();
    EXPECT_EQ(s.mode, defaults.mode);
    EXPECT_EQ(s.train_duration, defaults.train_duration);
    EXPECT_EQ(s.pushes.period, defaults.pushes.period);
    EXPECT_EQ(s.reward.k0_position, defaults.reward.k0_position);
    EXPECT_EQ(s.reward.tracking_weights, defaults.reward.tracking_weights);
    EXPECT_EQ(s.reward.tracking_scales, defaults.reward.tracking_scales);
    EXPECT_EQ(s.reward.failure_penalty, defaults.reward.failure_penalty);
    EXPECT_EQ(s.platform.lab_effects.delay, defaults.platform.lab_effects.delay);
    EXPECT_EQ(s.mpc.force_weight, defaults.mpc.force_weight);
    EXPECT_EQ(task->max_episode_steps(), 600);
    EXPECT_EQ(task->observation_space().dim(), name == "planar_lab" ? 11 : 20);
    EXPECT_EQ(task->info_names().front(), "reward_control");
    EXPECT_NE(std::find(task->info_names().begin(), task->info_names().end(), "success"),
              task->info_names().end());
    EXPECT_EQ(planar->InfoIndex("reward_tracking") >= 0, name == "planar_lab_mpc");
  }
  // The defaults without a file, and test mode's length.
  EXPECT_EQ(MakeTask("planar_lab")->max_episode_steps(), 600);
  EXPECT_EQ(FromYaml("planar_lab", "task:\n  mode: test\n")->max_episode_steps(), 1000);
}

TEST(PlanarLabTask, BadConfigValuesNameTheField) {
  const auto expect_field = [](const std::string& name, const std::string& yaml,
                               const std::string& field) {
    EXPECT_THAT([&] { FromYaml(name, yaml); }, ThrowsMessage<InputError>(HasSubstr(field)))
        << yaml;
  };
  expect_field("planar_lab", "task:\n  mode: eval\n", "task.mode");
  expect_field("planar_lab", "task:\n  pushes:\n    jitter: 20\n", "task.pushes.jitter");
  expect_field("planar_lab", "task:\n  pushes:\n    period: 30\n", "task.test_duration");
  expect_field("planar_lab", "task:\n  start:\n    max_distance: 3\n", "task.start.max_distance");
  expect_field("planar_lab", "task:\n  train_duration: -1\n", "task.train_duration");
  expect_field("planar_lab", "reward:\n  k0_position: 0\n", "reward.k0_position");
  expect_field("planar_lab", "reward:\n  control_weights: [1, -1, 1]\n", "reward.control_weights[1]");
  expect_field("planar_lab", "platform:\n  mass: -2\n", "platform.mass");
  expect_field("planar_lab", "task:\n  colour: red\n", "task.colour");
  // planar_lab has no planner: an mpc section is an unknown key.
  expect_field("planar_lab", "mpc:\n  horizon: 10\n", "mpc");
  expect_field("planar_lab_mpc", "mpc:\n  horizon: 1\n", "mpc.horizon");
  expect_field("planar_lab_mpc", "mpc:\n  stage_dt: 0.2\n  replan_period: 0.2\n", "mpc.stage_dt");
}

TEST(PlanarLabTask, SameSeedGivesTheSameEpisode) {
  for (bool with_mpc : {false, true}) {
    PlanarLabTaskSpec spec;
    spec.mode = PlanarLabMode::kTest;  // all lab effects on, plus pushes
    PlanarLabTask a(spec, with_mpc), b(spec, with_mpc);
    Eigen::VectorXd oa(a.observation_space().dim()), ob(b.observation_space().dim());
    // b first runs another episode: Reset(seed) must forget it.
    b.Reset(99, ob);
    Trace ignored;
    RunSteps(&b, 50, 5, &ignored);
    a.Reset(7, oa);
    b.Reset(7, ob);
    EXPECT_EQ(oa, ob);
    Trace ta, tb;
    RunSteps(&a, 1000, 3, &ta);
    RunSteps(&b, 1000, 3, &tb);
    ExpectSameTrace(ta, tb);
    // Another seed gives another start.
    b.Reset(8, ob);
    EXPECT_NE(oa.head<3>(), ob.head<3>());
  }
}

TEST(PlanarLabTask, ResetDrawsStartsInsideTheStartRegion) {
  PlanarLabTask task(PlanarLabTaskSpec(), false);
  Eigen::VectorXd o(task.observation_space().dim());
  double farthest = 0.0, widest = 0.0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    task.Reset(seed, o);
    const PlanarVector& x = task.platform_state().x;
    farthest = std::max(farthest, x.head<2>().norm());
    widest = std::max(widest, std::fabs(x(2)));
    EXPECT_LE(x.head<2>().norm(), 1.0);
    EXPECT_LE(std::fabs(x(2)), 45.0 * kDeg);
    EXPECT_LE(x.segment<2>(3).norm(), 0.02);
    EXPECT_LE(std::fabs(x(5)), 1.0 * kDeg);
  }
  EXPECT_GT(farthest, 0.95);
  EXPECT_GT(widest, 43.0 * kDeg);
}

TEST(PlanarLabTask, SaveAndLoadContinueBitIdenticallyMidEpisode) {
  for (bool with_mpc : {false, true}) {
    PlanarLabTaskSpec spec;
    spec.mode = PlanarLabMode::kTest;
    PlanarLabTask task(spec, with_mpc);
    Eigen::VectorXd o(task.observation_space().dim());
    task.Reset(11, o);
    Trace head;
    RunSteps(&task, 237, 1, &head);  // past the first push window's start
    const std::string saved = task.SaveState();
    const std::unique_ptr<Task> clone = task.Clone();
    Trace reference;
    RunSteps(&task, 1000, 2, &reference);

    // A fresh task of the same configuration restores the saved state.
    PlanarLabTask restored(spec, with_mpc);
    Eigen::VectorXd o2(restored.observation_space().dim());
    restored.Reset(12345, o2);
    RunSteps(&restored, 10, 9, &head);
    restored.LoadState(saved);
    Trace again, cloned;
    RunSteps(&restored, 1000, 2, &again);
    RunSteps(clone.get(), 1000, 2, &cloned);
    ExpectSameTrace(reference, again);
    ExpectSameTrace(reference, cloned);
    EXPECT_EQ(restored.platform_state().x, task.platform_state().x);

    // Corrupt strings are InputErrors and leave the task alone.
    const std::string before = restored.SaveState();
    EXPECT_THROW(restored.LoadState(saved.substr(0, saved.size() - 3)), InputError);
    EXPECT_THROW(restored.LoadState(saved + "x"), InputError);
    EXPECT_THROW(restored.LoadState("garbage"), InputError);
    EXPECT_THROW(restored.LoadState(PlanarLabTask(spec, !with_mpc).SaveState()), InputError);
    EXPECT_EQ(restored.SaveState(), before);
  }
}

TEST(PlanarLabTask, StepAllocatesNothing) {
  for (bool with_mpc : {false, true}) {
    PlanarLabTaskSpec spec;
    spec.mode = PlanarLabMode::kTest;
    PlanarLabTask task(spec, with_mpc);
    Eigen::VectorXd o(task.observation_space().dim());
    Eigen::VectorXd info(task.info_names().size());
    Eigen::VectorXd action = Eigen::VectorXd::Zero(3);
    task.Reset(3, o);
    Rng actions(4);
    g_mallocs = 0;
    g_count_mallocs = true;
    // Whole episodes and resets (random actions soon leave the floor: terminated), with a push
    // schedule and re-plans every step for planar_lab_mpc.
    int steps = 0, episodes = 0;
    task.Reset(std::nullopt, o);
    for (; steps < 2500; ++steps) {
      if (with_mpc) {
        task.MpcAction(action);
      } else {
        for (int j = 0; j < 3; ++j) action[j] = actions.Uniform(-1.0, 1.0);
      }
      const StepOutcome outcome = task.Step(action, o, info);
      if (outcome.terminated || outcome.truncated) {
        task.Reset(std::nullopt, o);
        ++episodes;
      }
    }
    g_count_mallocs = false;
    EXPECT_GE(episodes, with_mpc ? 2 : 3);
    EXPECT_EQ(g_mallocs.load(), 0) << (with_mpc ? "planar_lab_mpc" : "planar_lab");
  }
  // The counter works: a std::vector allocates.
  g_mallocs = 0;
  g_count_mallocs = true;
  { std::vector<double> v(1000, 1.0); EXPECT_EQ(v[999], 1.0); }
  g_count_mallocs = false;
  EXPECT_GT(g_mallocs.load(), 0);
}

TEST(PlanarLabReward, TermsMatchTheFormulasWorkedByHand) {
  // u = (0.5, -0.2, 1), delta = 0.1 rad, sigma = 0.3 m at t = 30 s of 60 s: k = 1.5 k0, so
  // k_rot = 6 /rad, k_pos = 4.5 /m; -10 (0.25 + 0.04 + 1) = -12.9, 100 / (1 + e^0.6),
  // 10 / (1 + e^1.35).
  const PlanarRewardSpec spec;
  const PlanarRewardTerms terms = PlanarReward(spec, Eigen::Vector3d(0.5, -0.2, 1.0), 0.1, 0.3, 30.0, 60.0);
  EXPECT_DOUBLE_EQ(terms.control, -12.9);
  EXPECT_DOUBLE_EQ(terms.rotation, 35.43436937742045);
  EXPECT_DOUBLE_EQ(terms.position, 2.0587037180094736);
  EXPECT_DOUBLE_EQ(terms.total, -12.9 + 35.43436937742045 + 2.0587037180094736);
  EXPECT_EQ(terms.tracking, 0.0);
  // At the target the sigmoids pay half their weights; far away they vanish without overflow.
  const PlanarRewardTerms at_target = PlanarReward(spec, Eigen::Vector3d::Zero(), 0.0, 0.0, 0.0, 60.0);
  EXPECT_EQ(at_target.rotation, 50.0);
  EXPECT_EQ(at_target.position, 5.0);
  const PlanarRewardTerms far = PlanarReward(spec, Eigen::Vector3d::Zero(), 1e6, 1e6, 60.0, 60.0);
  EXPECT_EQ(far.rotation, 0.0);
  EXPECT_EQ(far.position, 0.0);
  EXPECT_DOUBLE_EQ(PlanarSharpness(3.0, 60.0, 60.0), 6.0);

  // Tracking: e = ref - agent = (-0.02, 0.05, 0.2, -0.02, 0.03, -0.1); groups (x', y') weight 1,
  // (x'', y'') weight 10, (theta', theta'') weight 5. Scales of 1 (the literal SI reading, every
  // error below 1): -(0.0029 + 10 * 0.0013 + 5 * 0.05) = -0.2659.
  PlanarVector ref, agent;
  ref << 0.1, -0.2, 0.3, 0.01, 0.02, -0.5;
  agent << 0.12, -0.25, 0.1, 0.03, -0.01, -0.4;
  PlanarRewardSpec literal = spec;
  literal.tracking_scales.setOnes();
  EXPECT_NEAR(PlanarTrackingTerm(literal, ref, agent), -0.2659, 1e-15);
  // Default scales (0.02, 0.05, 0.02, 0.5): scaled errors (-1, 2.5 | -0.4, 0.6 | 10 | -0.2);
  // squared up to 1, 2|e| - 1 beyond: (1 + 4) + 10 (0.16 + 0.36) + 5 (19 + 0.04) = 5 + 5.2 + 95.2.
  EXPECT_NEAR(PlanarTrackingTerm(spec, ref, agent), -105.4, 1e-12);
}

TEST(PlanarLabTask, StepRewardTermsMatchAHandComputationOnAFixedState) {
  // Ideal actuation, lab effects off, state x = (0.3, -0.4, 0.2, 0.1, 0.05, 0.1), action
  // (0, 0, 0.5): torque 0.5 * 4 sqrt(2) 0.15 = 0.42426 N m, 1.41421 rad/s^2 on 0.3 kg m^2; no
  // force. After 0.1 s (RK4 is exact for this polynomial motion): theta = 0.2 + 0.01 +
  // 0.5 * 1.41421 * 0.01 = 0.2170711, (x, y) = (0.31, -0.395). At t = 0.1 s of 60 s:
  // control -10 * 0.25 = -2.5; rotation 100 / (1 + exp(4 (1 + 0.1/60) 0.2170711)) = 29.531019;
  // position 10 / (1 + exp(3 (1 + 0.1/60) |(0.31, -0.395)|)) = 1.8110601.
  PlanarLabTask task(QuietSpec(PlanarLabMode::kTrain), false);
  Eigen::VectorXd o(task.observation_space().dim());
  Eigen::VectorXd info(task.info_names().size());
  task.Reset(1, o);
  PlanarVector x;
  x << 0.3, -0.4, 0.2, 0.1, 0.05, 0.1;
  task.SetState(x, o);
  EXPECT_EQ(o.head<3>(), x.head<3>());  // noise off: the observation is the true state
  const StepOutcome outcome = task.Step(Eigen::Vector3d(0.0, 0.0, 0.5), o, info);
  EXPECT_NEAR(task.platform_state().x(2), 0.2170710678118655, 1e-14);
  EXPECT_NEAR(info[task.InfoIndex("reward_control")], -2.5, 1e-15);
  EXPECT_NEAR(info[task.InfoIndex("reward_rotation")], 29.531019271359256, 1e-11);
  EXPECT_NEAR(info[task.InfoIndex("reward_position")], 1.8110600611429526, 1e-11);
  EXPECT_NEAR(outcome.reward, -2.5 + 29.531019271359256 + 1.8110600611429526, 1e-11);
  EXPECT_EQ(info[task.InfoIndex("success")], 0.0);
  EXPECT_NEAR(info[task.InfoIndex("time")], 0.1, 1e-15);
  // The observation: pose, sin/cos, velocity, previous action.
  EXPECT_NEAR(o(2), 0.2170710678118655, 1e-14);
  EXPECT_NEAR(o(3), std::sin(o(2)), 1e-15);
  EXPECT_EQ(o.segment<3>(8), Eigen::Vector3d(0.0, 0.0, 0.5));
  // Actions outside [-1, 1] are clipped (the control term sees the clipped action).
  task.Step(Eigen::Vector3d(3.0, 0.0, -2.0), o, info);
  EXPECT_NEAR(info[task.InfoIndex("reward_control")], -20.0, 1e-15);
  EXPECT_EQ(o.segment<3>(8), Eigen::Vector3d(1.0, 0.0, -1.0));
}

TEST(PlanarLabTask, TrackingTermIsTheGroupedDerivativeErrorAndVanishesForTheMpcWrench) {
  // Ideal actuation, lab effects off: the platform follows the MPC's own wrench as planned up to
  // the rotation of the body force with the heading inside a step, so the tracking term is
  // near 0, while a perturbed action costs visibly more.
  PlanarLabTask task(QuietSpec(PlanarLabMode::kTrain), true);
  Eigen::VectorXd o(task.observation_space().dim());
  Eigen::VectorXd info(task.info_names().size());
  Eigen::VectorXd action(3);
  task.Reset(21, o);
  const int tracking = task.InfoIndex("reward_tracking");
  double worst = 0.0, perturbed_best = -1e300;
  bool stable_at_end = false;
  for (int i = 0; i < task.max_episode_steps(); ++i) {
    task.MpcAction(action);
    EXPECT_EQ(action, o.segment<3>(17));  // the feed-forward is the MPC's action
    if (i == 100) {
      // Check the term itself on one step: the reference's and the true state's mean rates.
      PlanarLabTask probe = task;
      const double t = probe.platform_state().time;
      const double dt = probe.platform().control_step();
      PlanarVector r0, r1, unused;
      probe.planner()->Reference(t, &r0, &unused);
      probe.planner()->Reference(t + dt, &r1, &unused);
      const PlanarVector x0 = probe.platform_state().x;
      Eigen::VectorXd p_action = action;
      p_action[0] += 0.3;
      probe.Step(p_action, o, info);
      const PlanarVector agent = (probe.platform_state().x - x0) / dt;
      EXPECT_NEAR(info[tracking], PlanarTrackingTerm(probe.spec().reward, (r1 - r0) / dt, agent), 1e-15);
      perturbed_best = info[tracking];
    }
    const StepOutcome outcome = task.Step(action, o, info);
    worst = std::min(worst, info[tracking]);
    if (outcome.truncated) stable_at_end = info[task.InfoIndex("success")] == 1.0;
  }
  EXPECT_GT(worst, -1e-3);
  EXPECT_LT(perturbed_best, -1e-3);  // 0.3 of 2.83 N on 10 kg: 10 * 0.085^2 = 0.072
  EXPECT_TRUE(stable_at_end);        // train-mode success from the MPC-only controller
}

TEST(PlanarLabTask, LeavingTheFloorIsChargedTheFailurePenalty) {
  // Full thrust along body x runs off the floor; only that last step carries the penalty, and
  // the step's reward is its terms' sum.
  for (bool with_mpc : {false, true}) {
    PlanarLabTaskSpec spec;
    spec.reward.failure_penalty = 1234.0;
    PlanarLabTask task(spec, with_mpc);
    Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
    task.Reset(3, obs);
    const int failure = task.InfoIndex("reward_failure");
    StepOutcome o;
    int steps = 0;
    do {
      o = task.Step(Eigen::Vector3d(1.0, 0.0, 0.0), obs, info);
      ++steps;
      if (!o.terminated) {
        ASSERT_EQ(info[failure], 0.0);
      }
    } while (!o.terminated && !o.truncated);
    ASSERT_TRUE(o.terminated) << "full thrust stayed on the floor for " << steps << " steps";
    EXPECT_EQ(info[failure], -spec.reward.failure_penalty);
    double sum = info[task.InfoIndex("reward_control")] + info[task.InfoIndex("reward_rotation")] +
                 info[task.InfoIndex("reward_position")] + info[failure];
    if (with_mpc) sum += info[task.InfoIndex("reward_tracking")];
    EXPECT_NEAR(o.reward, sum, 1e-9 * std::fabs(sum));
    EXPECT_EQ(info[task.InfoIndex("success")], 0.0);
  }
  EXPECT_EQ(DefaultPlanarLabTaskSpec(false).reward.failure_penalty, 0.0);
  EXPECT_EQ(DefaultPlanarLabTaskSpec(true).reward.failure_penalty, 10000.0);
}

TEST(PlanarLabTask, TestModePushesFollowTheScheduleAndSuccessCountsRecoveries) {
  PlanarLabTaskSpec spec;
  spec.mode = PlanarLabMode::kTest;
  PlanarLabTask task(spec, true);
  Eigen::VectorXd o(task.observation_space().dim());
  Eigen::VectorXd info(task.info_names().size());
  Eigen::VectorXd action(3);
  int successes = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    task.Reset(seed, o);
    ASSERT_EQ(task.push_steps().size(), 4u);
    for (int i = 0; i < 4; ++i) {
      const int step = task.push_steps()[i];
      EXPECT_GE(step, 200 + 180 * i);
      EXPECT_LE(step, 260 + 180 * i);
      EXPECT_LE(task.push_jumps()[i].head<2>().norm(), 0.3);
      EXPECT_LE(std::fabs(task.push_jumps()[i](2)), 20.0 * kDeg);
    }
    std::vector<int> push_steps;
    double last_success = 0.0;
    for (int i = 0; i < task.max_episode_steps(); ++i) {
      task.MpcAction(action);
      const PlanarVector before = task.platform_state().x;
      const StepOutcome outcome = task.Step(action, o, info);
      if (info[task.InfoIndex("push")] == 1.0) push_steps.push_back(task.elapsed_steps());
      EXPECT_FALSE(outcome.terminated);
      EXPECT_EQ(outcome.truncated, i + 1 == task.max_episode_steps());
      if (!outcome.truncated) {
        EXPECT_EQ(info[task.InfoIndex("success")], 0.0);
      } else {
        last_success = info[task.InfoIndex("success")];
      }
      (void)before;
    }
    EXPECT_EQ(push_steps, task.push_steps());
    successes += last_success == 1.0;
  }
  // The MPC-only controller recovers from every push with the lab effects on.
  EXPECT_EQ(successes, 3);

  // Without control the platform does not recover: success stays 0.
  task.Reset(1, o);
  StepOutcome outcome;
  for (int i = 0; i < task.max_episode_steps() && !outcome.truncated && !outcome.terminated; ++i) {
    outcome = task.Step(Eigen::Vector3d::Zero(), o, info);
  }
  EXPECT_EQ(info[task.InfoIndex("success")], 0.0);
}

}  // namespace
}  // namespace sloshdock::tasks
