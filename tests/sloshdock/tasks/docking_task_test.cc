// The three docking tasks: determinism from the seed, bit-identical save/load mid-episode, no
// allocation in Step(), the same start as `sloshdock dock`, the residual's MPC base wrench, the
// reward terms in info, and one-line errors for bad configs.
#include "sloshdock/tasks/docking_task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.h"
#include "sloshdock/common/error.h"
#include "sloshdock/tasks/task_registry.h"

namespace sloshdock::tasks {
namespace {

using ::testing::HasSubstr;

const DockingTaskKind kKinds[] = {DockingTaskKind::kStandalone, DockingTaskKind::kMpcGuided,
                                  DockingTaskKind::kResidual};

// The defaults, with the paper's wrench action for the standalone task too (its default, the
// velocity action, has its own tests in docking_velocity_action_test.cc).
DockingTaskSpec SpecOf(DockingTaskKind kind) {
  DockingTaskSpec spec = DefaultDockingTaskSpec(kind);
  spec.action_mode = DockingActionMode::kWrench;
  return spec;
}

// A fixed, state-dependent action sequence (so that episodes differ when states differ).
Eigen::VectorXd ActionAt(int k, const Eigen::VectorXd& observation) {
  Eigen::VectorXd a(6);
  for (int i = 0; i < 6; ++i) a[i] = std::sin(0.37 * k + i) * 0.8 - 0.01 * observation[i % 3];
  return a;
}

struct Trace {
  std::vector<Eigen::VectorXd> observations, infos;
  std::vector<double> rewards;
  bool ended = false;
};

Trace RunSteps(Task* task, int steps, std::optional<std::uint64_t> seed, bool reset = true) {
  Trace t;
  // Without a reset the first action sees a zero observation (the same for every copy).
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(task->observation_space().dim());
  Eigen::VectorXd info(task->info_names().size());
  if (reset) task->Reset(seed, obs);
  for (int k = 0; k < steps; ++k) {
    const StepOutcome o = task->Step(ActionAt(k, obs), obs, info);
    t.observations.push_back(obs);
    t.infos.push_back(info);
    t.rewards.push_back(o.reward);
    if (o.terminated || o.truncated) {
      t.ended = true;
      break;
    }
  }
  return t;
}

// The MPC-only controller on the task's vehicle, scenario and faults, flown as `dock` flies it
// from the episode of `seed`.
dynamics::DockingEpisodeMetrics FlyMpcOnly(const DockingTaskSpec& spec, std::uint64_t seed) {
  DockingEpisode episode(DockingVehicle(spec, spec.fill), DockingTaskScenario(spec), spec.faults, spec.fdir);
  Rng rng(seed);
  episode.Reset(dynamics::SampleDockingInitialState(episode.scenario(), episode.model().orbit.mean_motion, &rng),
                seed);
  mpc::MpcDockingController controller(spec.mpc, spec.attitude, episode.scenario(), episode.model());
  MeasuredStateController measured(&controller);
  FlyDockingEpisode(&episode, &measured, nullptr);
  return episode.metrics();
}

void ExpectIdentical(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.rewards.size(), b.rewards.size());
  for (std::size_t k = 0; k < a.rewards.size(); ++k) {
    EXPECT_EQ(a.rewards[k], b.rewards[k]) << "step " << k;
    EXPECT_EQ(a.observations[k], b.observations[k]) << "step " << k;
    EXPECT_EQ(a.infos[k], b.infos[k]) << "step " << k;
  }
}

TEST(DockingTask, NamesSpacesAndInfo) {
  for (DockingTaskKind kind : kKinds) {
    DockingTask task(SpecOf(kind));
    EXPECT_EQ(task.name(), TaskName(kind));
    EXPECT_EQ(task.action_space().dim(), 6);
    EXPECT_EQ(task.observation_space().dim(), kind == DockingTaskKind::kStandalone ? 25 : 46);
    EXPECT_EQ(task.max_episode_steps(), 5000);  // training: 5000 s at 1 s
    EXPECT_EQ(task.info_names()[0], "success");
    EXPECT_EQ(task.info_names()[2], "reward_control");
    EXPECT_GE(task.InfoIndex("reward_tracking_angular_acceleration"), 0);
  }
  DockingTaskSpec test = SpecOf(DockingTaskKind::kStandalone);
  test.mode = TaskMode::kTest;
  test.observe_pendulum = true;
  DockingTask task(test);
  EXPECT_EQ(task.max_episode_steps(), 10000);
  EXPECT_EQ(task.observation_space().dim(), 31);
}

TEST(DockingTask, SameSeedSameEpisodeAndTheDockCommandsStart) {
  for (DockingTaskKind kind : kKinds) {
    DockingTask a(SpecOf(kind)), b(SpecOf(kind));
    const Trace ta = RunSteps(&a, 40, 1234), tb = RunSteps(&b, 40, 1234);
    ExpectIdentical(ta, tb);
    // Another seed gives another episode.
    DockingTask c(SpecOf(kind));
    const Trace tc = RunSteps(&c, 1, 1235);
    EXPECT_NE(tc.observations[0], ta.observations[0]);
  }
  // The start is the one `sloshdock dock` draws for the seed, and a fixed fill is kept.
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kStandalone);
  spec.fill = 0.3;
  DockingTask task(spec);
  Eigen::VectorXd obs(task.observation_space().dim());
  task.Reset(77, obs);
  Rng rng(77);
  const dynamics::TankerState start =
      dynamics::SampleDockingInitialState(task.spec().scenario, task.model().orbit.mean_motion, &rng);
  EXPECT_EQ(task.state().r_rsw, start.r_rsw);
  EXPECT_EQ(task.state().w_body, start.w_body);
  EXPECT_EQ(task.fill(), 0.3);
  EXPECT_EQ(obs[12], 0.3);
}

TEST(DockingTask, FillIsDrawnPerEpisodeInItsRange) {
  DockingTask task(SpecOf(DockingTaskKind::kStandalone));
  Eigen::VectorXd obs(task.observation_space().dim());
  double low = 1.0, high = 0.0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    task.Reset(seed, obs);
    low = std::min(low, task.fill());
    high = std::max(high, task.fill());
    EXPECT_NEAR(task.model().slosh.liquid_mass,
                900.0 * task.fill() * 4.0 / 3.0 * M_PI * 0.125, 1e-9);
  }
  EXPECT_GE(low, 0.1);
  EXPECT_LE(high, 0.9);
  EXPECT_LT(low, 0.3);
  EXPECT_GT(high, 0.7);
}

// The slosh model's domain randomisation. In train mode each episode's m1/mL, L1/R and damping
// ratio are the table's times factors from their ranges, and they vary between episodes; test mode
// flies the table's values; a saved mid-episode state keeps its factors.
TEST(DockingTask, SloshParametersAreRandomisedPerTrainingEpisodeInTheirRanges) {
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kMpcGuided);
  spec.fill = 0.5;
  spec.slosh_mass_scale = Eigen::Vector2d(0.8, 1.25);
  spec.slosh_length_scale = Eigen::Vector2d(0.9, 1.1);
  spec.slosh_damping_scale = Eigen::Vector2d(0.5, 2.0);
  DockingTaskSpec fixed = spec;
  fixed.slosh_mass_scale = fixed.slosh_length_scale = fixed.slosh_damping_scale = Eigen::Vector2d::Ones();
  DockingTask reference(fixed);
  Eigen::VectorXd obs(reference.observation_space().dim());
  reference.Reset(1, obs);
  const dynamics::SloshParams table = reference.model().slosh;
  DockingTask task(spec);
  double low[3] = {10, 10, 10}, high[3] = {0, 0, 0};
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    task.Reset(seed, obs);
    const dynamics::SloshParams& s = task.model().slosh;
    const double ratios[3] = {s.slosh_mass / table.slosh_mass, s.pendulum_length / table.pendulum_length,
                              s.damping_ratio / table.damping_ratio};
    for (int k = 0; k < 3; ++k) {
      low[k] = std::min(low[k], ratios[k]);
      high[k] = std::max(high[k], ratios[k]);
    }
  }
  const Eigen::Vector2d* ranges[3] = {&spec.slosh_mass_scale, &spec.slosh_length_scale, &spec.slosh_damping_scale};
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(low[k], (*ranges[k])(0) - 1e-12) << k;
    EXPECT_LE(high[k], (*ranges[k])(1) + 1e-12) << k;
    // Spread over most of the (log) range in 40 episodes.
    EXPECT_LT(std::log(low[k] / (*ranges[k])(0)), 0.2 * std::log((*ranges[k])(1) / (*ranges[k])(0))) << k;
    EXPECT_GT(std::log(high[k] / (*ranges[k])(0)), 0.8 * std::log((*ranges[k])(1) / (*ranges[k])(0))) << k;
  }
  // Mid-episode save and load: the same factors, and the same continuation.
  RunSteps(&task, 10, 7);
  const std::string saved = task.SaveState();
  DockingTask loaded(spec);
  loaded.LoadState(saved);
  EXPECT_EQ(loaded.model().slosh.slosh_mass, task.model().slosh.slosh_mass);
  EXPECT_EQ(loaded.model().slosh.hinge_damping, task.model().slosh.hinge_damping);
  ExpectIdentical(RunSteps(&task, 10, std::nullopt, false), RunSteps(&loaded, 10, std::nullopt, false));
  // Test mode: the table's values.
  spec.mode = TaskMode::kTest;
  DockingTask test(spec);
  test.Reset(3, obs);
  EXPECT_EQ(test.model().slosh.slosh_mass, table.slosh_mass);
  EXPECT_EQ(test.model().slosh.damping_ratio, table.damping_ratio);
  // A range that is not one names the field.
  const ConfigNode bad = ConfigNode::Parse("task:\n  slosh_damping_scale: [2, 1]\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking", &bad); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.slosh_damping_scale[1]")));
}

TEST(DockingTask, SaveAndLoadMidEpisodeContinueBitIdentically) {
  for (DockingTaskKind kind : kKinds) {
    DockingTask a(SpecOf(kind));
    RunSteps(&a, 25, 99);
    const std::string saved = a.SaveState();
    DockingTask b(SpecOf(kind));
    b.LoadState(saved);
    EXPECT_EQ(b.SaveState(), saved);
    const std::unique_ptr<Task> c = a.Clone();
    const Trace ta = RunSteps(&a, 30, std::nullopt, false);
    const Trace tb = RunSteps(&b, 30, std::nullopt, false);
    const Trace tc = RunSteps(c.get(), 30, std::nullopt, false);
    ExpectIdentical(ta, tb);
    ExpectIdentical(ta, tc);
  }
}

TEST(DockingTask, SaveAndLoadCarryTheDrawnFaultTimesAndTheDetection) {
  // A failure drawn early, so that the saved episode has it isolated; a drawn stuck-on window
  // still ahead.
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kMpcGuided);
  spec.faults.thrusters.failed_off.push_back({4, NumberOrRange(2.0, 8.0)});
  spec.faults.thrusters.stuck_on.push_back({9, NumberOrRange(40.0, 50.0), dynamics::ThrusterStuckOnFault::kForGood, 5.0});
  DockingTask a(spec);
  RunSteps(&a, 25, 99);
  const std::string saved = a.SaveState();
  DockingTask b(spec);
  b.LoadState(saved);
  EXPECT_EQ(b.SaveState(), saved);
  EXPECT_EQ(b.episode().truth_model().thruster_faults.failed_from, a.episode().truth_model().thruster_faults.failed_from);
  EXPECT_EQ(b.episode().truth_model().thruster_faults.stuck_on[0].start,
            a.episode().truth_model().thruster_faults.stuck_on[0].start);
  EXPECT_EQ(b.episode().excluded_thrusters(), a.episode().excluded_thrusters());
  const Trace ta = RunSteps(&a, 40, std::nullopt, false);
  const Trace tb = RunSteps(&b, 40, std::nullopt, false);
  ExpectIdentical(ta, tb);
}

TEST(DockingTask, LoadStateRejectsOtherStrings) {
  DockingTask task(SpecOf(DockingTaskKind::kMpcGuided));
  const std::string saved = task.SaveState();
  EXPECT_THROW(task.LoadState(""), InputError);
  EXPECT_THROW(task.LoadState(saved.substr(0, saved.size() / 2)), InputError);
  EXPECT_THROW(task.LoadState(saved + "x"), InputError);
  DockingTask standalone(SpecOf(DockingTaskKind::kStandalone));
  EXPECT_THAT([&] { task.LoadState(standalone.SaveState()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("docking_mpc")));
  EXPECT_EQ(task.SaveState(), saved);  // unchanged by the failures
}

TEST(DockingTask, StepAllocatesNothing) {
  for (DockingTaskKind kind : kKinds) {
    DockingTask task(SpecOf(kind));
    Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
    task.Reset(5, obs);
    // Warm up past the first re-plans.
    for (int k = 0; k < 5; ++k) task.Step(ActionAt(k, obs), obs, info);
    const Eigen::VectorXd action = ActionAt(0, obs);
    testing::StartCountingAllocations();
    for (int k = 0; k < 20; ++k) task.Step(action, obs, info);
    EXPECT_EQ(testing::StopCountingAllocations(), 0) << TaskName(kind);
  }
}

TEST(DockingTask, RewardTermsAddUpToTheRewardAndTrackingOnlyWithMpc) {
  for (DockingTaskKind kind : kKinds) {
    DockingTask task(SpecOf(kind));
    Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
    task.Reset(3, obs);
    const StepOutcome o = task.Step(ActionAt(0, obs), obs, info);
    double sum = 0.0;
    for (int i = 0; i < kDockingRewardTermCount; ++i) sum += info[2 + i];
    EXPECT_NEAR(sum, o.reward, 1e-9 * std::max(1.0, std::fabs(o.reward)));
    const double tracking = info[task.InfoIndex("reward_tracking_velocity_rate")];
    if (kind == DockingTaskKind::kStandalone) {
      EXPECT_EQ(tracking, 0.0);
    } else {
      EXPECT_LT(tracking, 0.0);
      // planner_iterations counts the QP iterations of the step's re-plan, if there was one:
      // over 30 steps they add up to the planner's own count since the reset's first plan.
      const long after_reset = task.controller()->planner().stats().total_iterations -
                               static_cast<long>(info[task.InfoIndex("planner_iterations")]);
      long counted = static_cast<long>(info[task.InfoIndex("planner_iterations")]);
      int replans = 0;
      for (int k = 1; k < 30; ++k) {
        task.Step(ActionAt(k, obs), obs, info);
        counted += static_cast<long>(info[task.InfoIndex("planner_iterations")]);
        replans += info[task.InfoIndex("planner_iterations")] > 0.0 ? 1 : 0;
      }
      EXPECT_GT(replans, 0);
      EXPECT_EQ(counted, task.controller()->planner().stats().total_iterations - after_reset);
    }
    EXPECT_GT(info[task.InfoIndex("impulse")], 0.0);
  }
}

TEST(DockingTask, ResidualWithZeroCorrectionFliesTheMpcOnlyController) {
  // With a zero action the residual task applies exactly the MPC-only wrench: its episode is the
  // one `sloshdock dock --controller mpc` flies, to contact.
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kResidual);
  spec.fill = 0.5;
  spec.mode = TaskMode::kTest;
  DockingTask task(spec);
  Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
  task.Reset(1003, obs);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  StepOutcome o;
  do {
    o = task.Step(zero, obs, info);
  } while (!o.terminated && !o.truncated);
  const dynamics::DockingEpisodeMetrics mpc_only = FlyMpcOnly(spec, 1003);
  EXPECT_EQ(task.metrics().outcome, mpc_only.outcome);
  EXPECT_EQ(task.metrics().steps, mpc_only.steps);
  EXPECT_EQ(task.metrics().control_effort, mpc_only.control_effort);
  EXPECT_EQ(task.metrics().outcome, dynamics::DockingOutcome::kDocked);
  EXPECT_TRUE(o.terminated);
  EXPECT_EQ(info[0], 1.0);  // success
  // The docking bonus and its part that falls with the time to dock.
  EXPECT_NEAR(info[task.InfoIndex("reward_terminal")],
              spec.reward.docking_bonus +
                  spec.reward.docking_time_bonus * (1.0 - task.metrics().elapsed_time / spec.test_time_limit) +
                  (task.metrics().docked_precisely
                       ? spec.reward.precision_bonus *
                             ContactPrecisionScore(spec.scenario.precision, task.metrics().final_errors)
                       : 0.0),
              1e-9);
}

TEST(DockingTask, TheImpulseTermChargesTheStepsThrusterImpulse) {
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kResidual);
  spec.reward.impulse = 3.0;
  DockingTask task(spec);
  Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
  task.Reset(4, obs);
  for (int k = 0; k < 5; ++k) {
    task.Step(ActionAt(k, obs), obs, info);
    EXPECT_GT(info[task.InfoIndex("impulse")], 0.0);
    EXPECT_DOUBLE_EQ(info[task.InfoIndex("reward_impulse")], -3.0 * info[task.InfoIndex("impulse")]);
  }
}

TEST(DockingTask, ResidualBoundTapersToZeroBeforeThePort) {
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kResidual);  // taper 10 m, off 3 m
  spec.residual_fraction = 0.25;
  EXPECT_DOUBLE_EQ(ResidualBound(spec, 50.0), 0.25);
  EXPECT_DOUBLE_EQ(ResidualBound(spec, 10.0), 0.25);
  EXPECT_DOUBLE_EQ(ResidualBound(spec, 6.5), 0.125);
  EXPECT_DOUBLE_EQ(ResidualBound(spec, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(ResidualBound(spec, 0.5), 0.0);
  spec.residual_taper_distance = 0.0;  // no taper
  EXPECT_DOUBLE_EQ(ResidualBound(spec, 0.5), 0.25);
}

TEST(DockingTask, ResidualWithAConstantFullCorrectionMostlyDocks) {
  // The MPC has no integral action, so a correction still acting near the port would leave an
  // offset at contact; with the bound at zero inside 3 m, the largest constant correction on
  // any axis, either sign, still ends docked, except along W, which the fuel guidance's 20 s
  // transfer stages do not reject: there it left the zone in 2 of 8 episodes (measured; the
  // residual's bound of 5 % is chosen by this, see DefaultDockingTaskSpec).
  DockingTask task(SpecOf(DockingTaskKind::kResidual));
  Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
  int failures_along_w = 0;
  for (int axis = 0; axis < 6; ++axis) {
    for (double sign : {1.0, -1.0}) {
      for (std::uint64_t seed : {2u, 3u, 4u, 5u}) {
        Eigen::VectorXd action = Eigen::VectorXd::Zero(6);
        action[axis] = sign;
        task.Reset(seed, obs);
        StepOutcome o;
        do {
          o = task.Step(action, obs, info);
        } while (!o.terminated && !o.truncated);
        if (axis == 2 && task.metrics().outcome == dynamics::DockingOutcome::kLeftZone) {
          ++failures_along_w;
          continue;
        }
        EXPECT_EQ(task.metrics().outcome, dynamics::DockingOutcome::kDocked)
            << "seed " << seed << " axis " << axis << " sign " << sign << ": "
            << dynamics::ToString(task.metrics().outcome);
      }
    }
  }
  EXPECT_LE(failures_along_w, 2);
}

TEST(DockingTask, AFailedEndIsCharged) {
  // Zero thrust on the standalone task drifts out of the zone; the last step carries the
  // failure penalty and no step before it has a terminal term.
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kStandalone);
  DockingTask task(spec);
  Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  for (std::uint64_t seed = 1;; ++seed) {
    ASSERT_LT(seed, 50u) << "no seed drifted out of the zone";
    task.Reset(seed, obs);
    StepOutcome o;
    do {
      o = task.Step(zero, obs, info);
      if (!o.terminated && !o.truncated) {
        ASSERT_EQ(info[task.InfoIndex("reward_terminal")], 0.0);
      }
    } while (!o.terminated && !o.truncated);
    if (task.metrics().outcome != dynamics::DockingOutcome::kLeftZone) continue;
    EXPECT_TRUE(o.terminated);
    EXPECT_EQ(info[task.InfoIndex("reward_terminal")], -spec.reward.failure_penalty);
    break;
  }
}

TEST(DockingTask, TheFailurePenaltyIsChargedOnceWhenTheFailureIsDecided) {
  // Full thrust along body +x (about +S, toward the target) from random starts: the chaser runs
  // into the keep-out sphere (an immediate end) or, inside the corridor, breaks the speed limit
  // and flies on to contact. Each failed episode is charged exactly once, at the step of its
  // first violation.
  DockingTask task(SpecOf(DockingTaskKind::kStandalone));
  Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
  Eigen::VectorXd push = Eigen::VectorXd::Zero(6);
  push[0] = 1.0;
  const int terminal = task.InfoIndex("reward_terminal");
  int charged_before_the_end = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    task.Reset(seed, obs);
    int charges = 0, charge_step = -1, first_violation_step = -1, step = 0;
    StepOutcome o;
    do {
      o = task.Step(push, obs, info);
      if (first_violation_step < 0 && task.metrics().violated) first_violation_step = step;
      if (info[terminal] != 0.0) {
        EXPECT_EQ(info[terminal], -task.spec().reward.failure_penalty);
        ++charges;
        charge_step = step;
      }
      ++step;
    } while (!o.terminated && !o.truncated);
    if (task.metrics().outcome == dynamics::DockingOutcome::kDocked) continue;
    if (!task.metrics().violated && task.metrics().outcome == dynamics::DockingOutcome::kTimeLimit) continue;
    EXPECT_EQ(charges, 1) << "seed " << seed;
    if (first_violation_step >= 0) {
      EXPECT_EQ(charge_step, first_violation_step) << "seed " << seed;
    }
    if (charge_step < step - 1) ++charged_before_the_end;
  }
  EXPECT_GT(charged_before_the_end, 0) << "no episode broke the speed limit before its end";
}

TEST(DockingTask, DefaultsSaturateThePenaltiesExceptForTheResidual) {
  EXPECT_EQ(DefaultDockingTaskSpec(DockingTaskKind::kStandalone).reward.penalty_saturation, 50.0);
  EXPECT_EQ(DefaultDockingTaskSpec(DockingTaskKind::kMpcGuided).reward.penalty_saturation, 50.0);
  EXPECT_EQ(DefaultDockingTaskSpec(DockingTaskKind::kResidual).reward.penalty_saturation, 0.0);
  EXPECT_EQ(DefaultDockingTaskSpec(DockingTaskKind::kMpcGuided).kind, DockingTaskKind::kMpcGuided);
  // Thrashing with full random actions: no step's penalties fall below -50 with the saturation.
  DockingTask task(SpecOf(DockingTaskKind::kMpcGuided));
  Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
  task.Reset(5, obs);
  Rng rng(11);
  Eigen::VectorXd action(6);
  double raw_worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < 6; ++i) action[i] = rng.Uniform(-1.0, 1.0);
    const StepOutcome o = task.Step(action, obs, info);
    const double bonuses = info[task.InfoIndex("reward_attitude")] + info[task.InfoIndex("reward_position")];
    // The ends and the per-step time cost are not penalties the saturation bounds.
    const double end = info[task.InfoIndex("reward_terminal")] + info[task.InfoIndex("reward_time")];
    EXPECT_GE(o.reward - bonuses - end, -50.0 - 1e-9) << "step " << k;
    raw_worst = std::min(raw_worst, o.reward - bonuses - end - info[task.InfoIndex("reward_saturation")]);
    if (o.terminated || o.truncated) break;
  }
  EXPECT_LT(raw_worst, -50.0) << "the random actions never thrashed enough to test the bound";
}

TEST(DockingTask, TheWrenchExponentShapesTheActionAndItsInverseTheMpcAction) {
  Eigen::Matrix<double, 6, 1> a;
  a << 0.5, -0.5, 0.1, -1.0, 0.0, 2.0;  // the last is clipped to 1
  Eigen::Matrix<double, 6, 1> w2;
  w2 << 0.25, -0.25, 0.01, -1.0, 0.0, 1.0;
  EXPECT_TRUE(WrenchFromShapedAction(2.0, a).isApprox(w2, 1e-15));
  Eigen::Matrix<double, 6, 1> clipped = a;
  clipped[5] = 1.0;
  EXPECT_EQ(WrenchFromShapedAction(1.0, a), clipped);
  EXPECT_TRUE(ShapedActionForWrench(2.0, w2).isApprox(clipped, 1e-15));
  Eigen::Matrix<double, 6, 1> w3;
  w3 << 0.125, -0.125, 0.001, -1.0, 0.0, 1.0;
  EXPECT_TRUE(WrenchFromShapedAction(3.0, a).isApprox(w3, 1e-15));
  EXPECT_TRUE(ShapedActionForWrench(3.0, w3).isApprox(clipped, 1e-14));

  // In the task: an action of 0.5 on one axis at p = 2 fires a quarter of the axis limit, which
  // the reward's action penalty sees; and flying the observed MPC-only action docks as the
  // MPC-only controller does (the observation carries the action that commands its wrench).
  for (double exponent : {1.0, 2.0}) {
    DockingTaskSpec spec = SpecOf(DockingTaskKind::kMpcGuided);
    spec.wrench_exponent = exponent;
    spec.fill = 0.5;
    spec.mode = TaskMode::kTest;
    DockingTask task(spec);
    Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
    task.Reset(1003, obs);
    const int guide = task.guide_action_offset();
    ASSERT_GE(guide, 0);
    StepOutcome o;
    do {
      o = task.Step(obs.segment(guide, 6), obs, info);
    } while (!o.terminated && !o.truncated);
    EXPECT_EQ(task.metrics().outcome, dynamics::DockingOutcome::kDocked) << "p = " << exponent;
    EXPECT_TRUE(task.metrics().docked_precisely) << "p = " << exponent;

    DockingTask probe(spec);
    probe.Reset(1003, obs);
    Eigen::VectorXd one_axis = Eigen::VectorXd::Zero(6);
    one_axis[0] = 0.5;
    probe.Step(one_axis, obs, info);
    const double applied = std::pow(0.5, exponent);
    EXPECT_NEAR(info[probe.InfoIndex("reward_control")],
                -spec.reward.action[0] * applied * applied, 1e-12)
        << "p = " << exponent;
  }
  // The exponent shapes a wrench action only.
  const ConfigNode residual = ConfigNode::Parse("task:\n  wrench_exponent: 2\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking_residual", &residual); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.wrench_exponent")));
  const ConfigNode velocity = ConfigNode::Parse("task:\n  action_mode: velocity\n  wrench_exponent: 2\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking", &velocity); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.wrench_exponent")));
  const ConfigNode range = ConfigNode::Parse("task:\n  wrench_exponent: 0.5\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking_mpc", &range); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.wrench_exponent")));
}

TEST(DockingTask, FaultsActOnTheTruthAndTheResidualAtZeroFliesTheFaultyMpcOnlyEpisode) {
  // With navigation errors, a weak thruster set and a heavier truth, the residual task at zero
  // correction is the MPC-only controller behind the same navigation errors flying the same
  // faulty truth (the path of `dock --controller mpc --faults`), to contact.
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kResidual);
  spec.fill = 0.5;
  spec.mode = TaskMode::kTest;
  spec.faults.navigation.position_noise = 0.005;
  spec.faults.navigation.attitude_bias_deg = 0.05;
  spec.faults.thrusters.thrust_scale.fill(0.9);
  spec.faults.mass.dry_mass = 0.1;
  DockingTask task(spec);
  EXPECT_NE(task.truth_model().dry_mass, task.model().dry_mass);
  Eigen::VectorXd obs(task.observation_space().dim()), info(task.info_names().size());
  task.Reset(1003, obs);
  // The observation is the measured state: its position is not the truth's.
  EXPECT_NE(Eigen::Vector3d(obs.head<3>()), task.state().r_rsw - dynamics::DockedPosition(task.spec().scenario));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  StepOutcome o;
  do {
    o = task.Step(zero, obs, info);
  } while (!o.terminated && !o.truncated);

  const dynamics::DockingEpisodeMetrics mpc_only = FlyMpcOnly(spec, 1003);
  EXPECT_EQ(task.metrics().outcome, mpc_only.outcome);
  EXPECT_EQ(task.metrics().steps, mpc_only.steps);
  EXPECT_EQ(task.metrics().control_effort, mpc_only.control_effort);
  EXPECT_EQ(task.metrics().final_errors.lateral_misalignment, mpc_only.final_errors.lateral_misalignment);

  // A mid-episode save with navigation errors continues bit-identically (their generator and
  // bias are part of the state).
  DockingTask copy(spec);
  copy.Reset(77, obs);
  for (int k = 0; k < 40; ++k) copy.Step(ActionAt(k, obs), obs, info);
  DockingTask resumed(spec);
  resumed.LoadState(copy.SaveState());
  Eigen::VectorXd obs_a = obs, obs_b = obs, info_b = info;
  for (int k = 40; k < 60; ++k) {
    copy.Step(ActionAt(k, obs_a), obs_a, info);
    resumed.Step(ActionAt(k, obs_b), obs_b, info_b);
    ASSERT_EQ(obs_a, obs_b) << "step " << k;
  }
}

TEST(DockingTask, BadConfigValuesNameTheField) {
  const ConfigNode fill = ConfigNode::Parse("task:\n  fill: 1.2\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking", &fill); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.fill")));
  const ConfigNode range = ConfigNode::Parse("task:\n  fill_min: 0.5\n  fill_max: 0.4\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking_mpc", &range); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.fill_max")));
  const ConfigNode off = ConfigNode::Parse("task:\n  residual_off_distance: 10\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking_residual", &off); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.residual_off_distance")));
  const ConfigNode residual = ConfigNode::Parse("task:\n  residual_fraction: -0.1\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking_residual", &residual); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.residual_fraction")));
  const ConfigNode unknown = ConfigNode::Parse("task:\n  fil: 0.3\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking", &unknown); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("task.fil")));
  const ConfigNode weight = ConfigNode::Parse("reward:\n  slosh_force: -1\n", "t.yaml");
  EXPECT_THAT([&] { MakeTask("docking", &weight); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("reward.slosh_force")));
  // The resolved YAML reads back to the same spec.
  DockingTaskSpec spec = SpecOf(DockingTaskKind::kResidual);
  spec.fill = 0.7;
  spec.residual_fraction = 0.1;
  const ConfigNode root = ConfigNode::Parse(DockingTaskSpecToYaml(spec), "resolved");
  DockingTaskSpec back;
  back.kind = DockingTaskKind::kResidual;
  ReadDockingTaskSpec(root, &back);
  EXPECT_NO_THROW(root.RequireAllKeysUsed());
  EXPECT_EQ(DockingTaskSpecToYaml(back), DockingTaskSpecToYaml(spec));
}

}  // namespace
}  // namespace sloshdock::tasks
