// The standalone docking task's hierarchical action (task.action_mode: velocity): the
// commanded-velocity shape, the inner loop tracking a command, a hand-written guidance law docking
// through it, and the shaped reward ranking docking above hovering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/tasks/docking_task.h"

namespace sloshdock::tasks {
namespace {

DockingTaskSpec VelocitySpec(double fill) {
  DockingTaskSpec spec = DefaultDockingTaskSpec(DockingTaskKind::kStandalone);
  spec.action_mode = DockingActionMode::kVelocity;
  spec.fill = fill;
  spec.slosh_mass_scale = spec.slosh_length_scale = spec.slosh_damping_scale = Eigen::Vector2d::Ones();
  return spec;
}

// The action that commands v [m/s] per axis (the inverse of CommandedVelocity).
Eigen::Vector3d ActionFor(const VelocityCommandSpec& s, const Eigen::Vector3d& v) {
  Eigen::Vector3d a;
  for (int i = 0; i < 3; ++i) {
    const double r = std::min(1.0, std::abs(v[i]) / s.speed_limit);
    a[i] = std::copysign(std::pow(r, 1.0 / s.exponent), v[i]);
  }
  return a;
}

// A guidance law a controls engineer would write: close the lateral (R, W) offset first, then
// approach along +S at a speed that falls with the distance and stays under the keep-out speed
// limit.
Eigen::Vector3d GuidanceVelocity(const DockingTask& task) {
  const dynamics::DockingScenarioSpec& sc = task.spec().scenario;
  const Eigen::Vector3d error = task.state().r_rsw - dynamics::DockedPosition(sc);
  const double along = -error.y();  // distance still to go along +S [m]
  Eigen::Vector3d v;
  v.x() = std::clamp(-0.02 * error.x(), -0.15, 0.15);
  v.z() = std::clamp(-0.02 * error.z(), -0.15, 0.15);
  const double lateral = std::hypot(error.x(), error.z());
  const bool aligned = lateral < 0.1 + 0.15 * std::max(0.0, along - 12.0);
  v.y() = aligned ? std::clamp(0.004 * along + 0.02, 0.0, 0.12) : 0.0;
  return v;
}

struct Flight {
  double episode_return = 0.0;
  dynamics::DockingOutcome outcome = dynamics::DockingOutcome::kRunning;
  double attitude_deg = 0.0, lateral = 0.0;
};

template <typename Policy>
Flight Fly(DockingTask* task, std::uint64_t seed, Policy policy) {
  Eigen::VectorXd obs(task->observation_space().dim());
  Eigen::VectorXd info(task->info_names().size());
  task->Reset(seed, obs);
  Flight f;
  for (int k = 0; k < task->max_episode_steps(); ++k) {
    const Eigen::VectorXd a = policy(*task);
    const StepOutcome o = task->Step(a, obs, info);
    f.episode_return += o.reward;
    if (o.terminated || o.truncated) break;
  }
  f.outcome = task->metrics().outcome;
  f.attitude_deg = info[task->InfoIndex("attitude_error_deg")];
  f.lateral = task->metrics().contact_lateral_misalignment;
  return f;
}

TEST(VelocityCommand, ShapeIsFinerNearZeroAndBoundedByTheLimit) {
  VelocityCommandSpec s;  // 0.2 m/s, exponent 2
  const Eigen::Vector3d v = CommandedVelocity(s, Eigen::Vector3d(0.5, -1.0, 3.0));
  EXPECT_DOUBLE_EQ(v.x(), 0.2 * 0.25);
  EXPECT_DOUBLE_EQ(v.y(), -0.2);
  EXPECT_DOUBLE_EQ(v.z(), 0.2);  // clipped
  s.exponent = 1.0;
  EXPECT_DOUBLE_EQ(CommandedVelocity(s, Eigen::Vector3d(0.5, 0, 0)).x(), 0.1);
  const Eigen::Vector3d back = CommandedVelocity(VelocityCommandSpec(), ActionFor(VelocityCommandSpec(),
                                                                                 Eigen::Vector3d(0.03, -0.07, 0.0)));
  EXPECT_NEAR(back.x(), 0.03, 1e-15);
  EXPECT_NEAR(back.y(), -0.07, 1e-15);
}

TEST(VelocityCommand, TheActionHasThreeEntriesAndOnlyTheStandaloneTaskTakesIt) {
  EXPECT_EQ(DefaultDockingTaskSpec(DockingTaskKind::kStandalone).action_mode, DockingActionMode::kVelocity);
  EXPECT_EQ(DefaultDockingTaskSpec(DockingTaskKind::kMpcGuided).action_mode, DockingActionMode::kWrench);
  DockingTask task(VelocitySpec(0.5));
  EXPECT_EQ(task.action_space().dim(), 3);
  EXPECT_EQ(task.observation_space().dim(), 25);
  DockingTaskSpec mpc = DefaultDockingTaskSpec(DockingTaskKind::kMpcGuided);
  mpc.action_mode = DockingActionMode::kVelocity;
  try {
    ValidateDockingTaskSpec(mpc);
    FAIL() << "velocity action accepted for docking_mpc";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("task.action_mode"), std::string::npos) << e.what();
  }
  DockingTaskSpec bad = VelocitySpec(0.5);
  bad.velocity.exponent = 0.5;
  EXPECT_THROW(ValidateDockingTaskSpec(bad), InputError);
}

TEST(VelocityCommand, TheInnerLoopTracksAConstantCommand) {
  DockingTask task(VelocitySpec(0.5));
  Eigen::VectorXd obs(task.observation_space().dim());
  Eigen::VectorXd info(task.info_names().size());
  task.Reset(3, obs);
  const Eigen::Vector3d v_cmd(0.05, 0.08, -0.03);
  const Eigen::Vector3d a = ActionFor(task.spec().velocity, v_cmd);
  for (int k = 0; k < 120; ++k) ASSERT_FALSE(task.Step(a, obs, info).terminated) << k;
  // Time constant 1 / gain = 5 s: after 120 s only the on/off thrusters' ripple and the slosh
  // remain.
  EXPECT_LT((task.state().v_rsw - v_cmd).norm(), 0.005) << task.state().v_rsw.transpose();
  EXPECT_LT(info[task.InfoIndex("attitude_error_deg")], 2.0);
}

TEST(VelocityCommand, AHandWrittenGuidanceLawDocksThroughTheInnerLoop) {
  for (double fill : {0.1, 0.5, 0.9}) {
    DockingTask task(VelocitySpec(fill));
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Flight f = Fly(&task, seed, [&](const DockingTask& t) -> Eigen::VectorXd {
        return ActionFor(t.spec().velocity, GuidanceVelocity(t));
      });
      EXPECT_EQ(f.outcome, dynamics::DockingOutcome::kDocked)
          << "fill " << fill << " seed " << seed << ": " << dynamics::ToString(f.outcome) << ", attitude "
          << f.attitude_deg << " deg, lateral " << f.lateral << " m";
    }
  }
}

TEST(VelocityCommand, TheGovernorCapsTheCommandAtTheScenariosSpeedLimitInsideTheKeepOutRadius) {
  const dynamics::DockingScenarioSpec sc = DefaultDockingTaskSpec(DockingTaskKind::kStandalone).scenario;
  VelocityCommandSpec s;  // margin 0.7, ramp 0.02 1/s
  const Eigen::Vector3d fast(0.0, 0.2, 0.2);
  // 5 m behind the port on the axis: |r - p_port| = 5, |r| = 6.5 < 10.
  const Eigen::Vector3d inside = sc.target_port + Eigen::Vector3d(0.0, -5.0, 0.0);
  const double cap_inside = 0.7 * (0.05 + 0.01 * 5.0);
  const Eigen::Vector3d governed = GovernedVelocity(s, sc, inside, fast);
  EXPECT_NEAR(governed.norm(), cap_inside, 1e-15);
  EXPECT_NEAR(governed.normalized().dot(fast.normalized()), 1.0, 1e-15);  // direction kept
  // 20 m from the target: the cap has risen by 0.02 x 10 m.
  const Eigen::Vector3d outside(0.0, -20.0, 0.0);
  const double cap_outside = 0.7 * (0.05 + 0.01 * 18.5) + 0.02 * 10.0;
  EXPECT_NEAR(GovernedVelocity(s, sc, outside, Eigen::Vector3d(0.0, 0.4, 0.0)).norm(), cap_outside, 1e-15);
  const Eigen::Vector3d slow(0.01, 0.02, 0.0);
  EXPECT_EQ(GovernedVelocity(s, sc, inside, slow), slow);  // under the cap: unchanged
  s.governor_margin = 0.0;
  EXPECT_EQ(GovernedVelocity(s, sc, inside, fast), fast);  // off
  s.governor_margin = 1.5;
  EXPECT_THROW(ValidateVelocityCommandSpec(s), InputError);
}

// An agent that rushes in at full command speed once aligned: with the governor it docks inside
// the speed limit (without it, a standalone learner hovered 12 m out: crossing into 10 m at the
// far-field speed broke the limit and cost the failure penalty).
TEST(VelocityCommand, ARushingAgentKeepsTheSpeedLimitOnlyThroughTheGovernor) {
  const auto rush = [](const DockingTask& t) -> Eigen::VectorXd {
    Eigen::Vector3d v = GuidanceVelocity(t);
    if (v.y() > 0.0) v.y() = t.spec().velocity.speed_limit;
    return ActionFor(t.spec().velocity, v);
  };
  for (const double margin : {0.7, 0.0}) {
    DockingTaskSpec spec = VelocitySpec(0.5);
    spec.velocity.governor_margin = margin;
    DockingTask task(spec);
    for (std::uint64_t seed : {1, 2}) {
      const Flight f = Fly(&task, seed, rush);
      if (margin > 0.0) {
        EXPECT_EQ(f.outcome, dynamics::DockingOutcome::kDocked) << "seed " << seed << ": " << dynamics::ToString(f.outcome);
        EXPECT_FALSE(task.metrics().violated) << "seed " << seed;
        EXPECT_EQ(task.metrics().peak_violation.speed, 0.0) << "seed " << seed;
      } else {
        EXPECT_GT(task.metrics().peak_violation.speed, 0.01) << "seed " << seed;
        EXPECT_NE(f.outcome, dynamics::DockingOutcome::kDocked) << "seed " << seed;
      }
    }
  }
}

TEST(VelocityCommand, TheGateRemovesClosingOutsideItsConeAndWideningInsideTheSphere) {
  const dynamics::DockingScenarioSpec sc = DefaultDockingTaskSpec(DockingTaskKind::kStandalone).scenario;
  const VelocityCommandSpec s;  // gate cone 0.6, margin 3 m
  const Eigen::Vector3d toward(0.05, 0.1, 0.0);
  // Far out: untouched.
  EXPECT_EQ(GatedVelocity(s, sc, Eigen::Vector3d(20.0, -30.0, 0.0), toward), toward);
  // On the axis 7 m behind the docked position: inside the cone, untouched.
  EXPECT_EQ(GatedVelocity(s, sc, Eigen::Vector3d(0.0, -9.5, 0.0), toward), toward);
  // 11 m out, 6 m off the axis (6.7 m to go: the gate radius there is 0.05 + 0.6 x 6.7 x
  // tan 20 deg = 1.5 m): no component toward the centre is left.
  const Eigen::Vector3d r_out(6.0, -std::sqrt(121.0 - 36.0), 0.0);
  const Eigen::Vector3d v_out = GatedVelocity(s, sc, r_out, Eigen::Vector3d(-0.1, 0.1, 0.0));
  EXPECT_NEAR(v_out.dot(r_out.normalized()), 0.0, 1e-15);
  // Inside the sphere, 1 m off the axis 1 m to go (gate radius 0.27 m): neither closing nor
  // widening; narrowing toward the axis is kept in part.
  const Eigen::Vector3d r_in(1.0, -3.5, 0.0);
  const Eigen::Vector3d v_in = GatedVelocity(s, sc, r_in, Eigen::Vector3d(0.05, 0.05, 0.0));
  EXPECT_GE(v_in.dot(r_in.normalized()), -1e-15);  // no closing
  EXPECT_LE(v_in.x(), 1e-15);                      // no widening
  EXPECT_LT(GatedVelocity(s, sc, r_in, Eigen::Vector3d(-0.05, 0.0, 0.0)).x(), 0.0);
  VelocityCommandSpec off = s;
  off.gate_cone = 0.0;
  EXPECT_EQ(GatedVelocity(off, sc, r_in, toward), toward);
}

// A naive pursuit (the velocity straight at the docked position, no alignment logic): through
// the gate it docks; without the gate it cuts into the keep-out sphere outside the corridor.
TEST(VelocityCommand, ANaivePursuitDocksOnlyThroughTheGate) {
  const auto pursue = [](const DockingTask& t) -> Eigen::VectorXd {
    const Eigen::Vector3d error = t.state().r_rsw - dynamics::DockedPosition(t.spec().scenario);
    Eigen::Vector3d v = -0.01 * error;
    for (int i = 0; i < 3; ++i) v[i] = std::clamp(v[i], -0.15, 0.15);
    return ActionFor(t.spec().velocity, v);
  };
  for (const double cone : {0.6, 0.0}) {
    DockingTaskSpec spec = VelocitySpec(0.5);
    spec.velocity.gate_cone = cone;
    DockingTask task(spec);
    int docked = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const Flight f = Fly(&task, seed, pursue);
      docked += f.outcome == dynamics::DockingOutcome::kDocked;
      std::printf("gate cone %.1f seed %d: %s\n", cone, static_cast<int>(seed), dynamics::ToString(f.outcome));
    }
    if (cone > 0.0) {
      EXPECT_EQ(docked, 8);
    } else {
      EXPECT_LE(docked, 6);
    }
  }
}

TEST(VelocityCommand, TheZoneKeeperStopsTheChaserInsideTheZone) {
  const dynamics::DockingScenarioSpec sc = DefaultDockingTaskSpec(DockingTaskKind::kStandalone).scenario;
  VelocityCommandSpec s;  // ramp 0.02 1/s, margin 1 m; W walls at +-10 m
  const Eigen::Vector3d r(0.0, -50.0, 7.0);
  const Eigen::Vector3d v = ZoneKeptVelocity(s, sc, r, Eigen::Vector3d(0.1, 0.1, 0.2));
  EXPECT_DOUBLE_EQ(v.z(), 0.02 * (10.0 - 7.0 - 1.0));  // toward +W: 2 m to its stop
  EXPECT_DOUBLE_EQ(v.x(), 0.1);                          // 59 m from the R walls: untouched
  EXPECT_DOUBLE_EQ(ZoneKeptVelocity(s, sc, r, Eigen::Vector3d(0, 0, -0.2)).z(), -0.2);  // away from it
  // A constant full command toward +W: with the keeper the chaser stops inside, without it it
  // leaves the zone.
  for (const double ramp : {0.02, 0.0}) {
    DockingTaskSpec spec = VelocitySpec(0.5);
    spec.velocity.zone_ramp = ramp;
    DockingTask task(spec);
    const Flight f = Fly(&task, 3, [](const DockingTask&) -> Eigen::VectorXd { return Eigen::Vector3d(0.0, 0.0, 1.0); });
    if (ramp > 0.0) {
      EXPECT_EQ(f.outcome, dynamics::DockingOutcome::kTimeLimit) << dynamics::ToString(f.outcome);
      EXPECT_LT(task.state().r_rsw.z(), sc.zone_max.z() - 0.5);
    } else {
      EXPECT_EQ(f.outcome, dynamics::DockingOutcome::kLeftZone) << dynamics::ToString(f.outcome);
    }
  }
}

// On a fixed start, hovering (a zero velocity command: the inner loop holds the start) returns
// less than docking under the default reward; under the paper's literal per-step bonuses it
// returns more, which is why agents trained on the literal reward learned to hover.
TEST(VelocityCommand, HoveringReturnsLessThanDockingUnderTheShapedRewardAndMoreUnderTheLiteral) {
  for (const bool literal : {false, true}) {
    DockingTaskSpec spec = VelocitySpec(0.5);
    if (literal) PinPreShapingRewardDefaults(&spec.reward);
    DockingTask task(spec);
    const auto guide = [](const DockingTask& t) -> Eigen::VectorXd {
      return ActionFor(t.spec().velocity, GuidanceVelocity(t));
    };
    const auto hover = [](const DockingTask&) -> Eigen::VectorXd { return Eigen::Vector3d::Zero(); };
    for (std::uint64_t seed : {1, 2}) {
      const Flight docking = Fly(&task, seed, guide);
      const Flight hovering = Fly(&task, seed, hover);
      ASSERT_EQ(docking.outcome, dynamics::DockingOutcome::kDocked);
      ASSERT_EQ(hovering.outcome, dynamics::DockingOutcome::kTimeLimit);
      if (literal) {
        EXPECT_GT(hovering.episode_return, docking.episode_return) << "seed " << seed;
      } else {
        EXPECT_LT(hovering.episode_return, docking.episode_return) << "seed " << seed;
        // Docking earns the terminal bonus; hovering pays the step cost for 5000 s.
        EXPECT_GT(docking.episode_return, 5000.0);
        EXPECT_LT(hovering.episode_return, -4000.0);
      }
      std::printf("%s seed %d: docking %.1f, hovering %.1f\n", literal ? "per_step " : "potential",
                  static_cast<int>(seed), docking.episode_return, hovering.episode_return);
    }
  }
}

}  // namespace
}  // namespace sloshdock::tasks
