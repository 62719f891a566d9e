// The planar MPC planner: its QP solved by Ipopt gives the same plan, the input box lies in
// the thrusters' wrench set and holds along the plan, Reference() is consistent with its own
// derivative and with the plan, and the closed loop on the ideal platform reaches the
// stability thresholds of docs/physics.md 6 in the time derived below.
#include "sloshdock/mpc/planar/planar_mpc.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/mpc/qp/ipopt_qp_solver.h"

namespace sloshdock::mpc {
namespace {

using dynamics::PlanarVector;
using ::testing::HasSubstr;

constexpr double kDeg = M_PI / 180.0;

dynamics::PlanarPlatformSpec IdealPlatformSpec() {
  dynamics::PlanarPlatformSpec spec;
  spec.actuation = dynamics::PlanarActuation::kIdeal;
  spec.lab_effects.measurement_noise = false;
  spec.lab_effects.actuation_delay = false;
  spec.lab_effects.floor_slope = false;
  return spec;
}

// 1 m from the target along a diagonal, 45 deg off, drifting.
PlanarVector FarState() {
  PlanarVector x;
  x << 0.8, -0.6, 45.0 * kDeg, 0.05, 0.02, -0.1;
  return x;
}

TEST(PlanarMpc, PlanMatchesIpoptOnTheSameQp) {
  const dynamics::PlanarPlatformModel platform(IdealPlatformSpec());
  PlanarMpcPlanner planner(PlanarMpcSpec(), platform);
  const QpResult& result = planner.Plan(0.0, FarState());
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;

  IpoptOcpQpSolver<6, 3> ipopt;
  IpoptQpSettings settings;
  settings.tolerance = 1e-11;
  ASSERT_EQ(ipopt.Setup(planner.last_qp(), settings).status, QpStatus::kSolved);
  const QpResult oracle = ipopt.Solve();
  ASSERT_EQ(oracle.status, QpStatus::kSolved) << oracle.message;

  // Same objective and the same trajectory (inputs in N, states in SI units).
  EXPECT_NEAR(result.objective, oracle.objective, 1e-6 * std::max(1.0, std::fabs(oracle.objective)));
  const PlanarMpcPlan& plan = planner.plan();
  double input_gap = 0.0, state_gap = 0.0;
  for (int k = 0; k < planner.spec().horizon; ++k) {
    input_gap = std::max(input_gap, (plan.wrenches[k] - ipopt.solution().u[k]).cwiseAbs().maxCoeff());
    state_gap = std::max(state_gap, (plan.states[k + 1] - ipopt.solution().x[k + 1]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(input_gap, 1e-5);
  EXPECT_LT(state_gap, 1e-6);
  // The plan starts at the measured state with the heading wrapped.
  EXPECT_EQ(plan.states[0], FarState());
}

TEST(PlanarMpc, HeadingIsWrappedAtPlanTime) {
  // 45 deg plus two whole turns plans exactly like 45 deg.
  const dynamics::PlanarPlatformModel platform(IdealPlatformSpec());
  PlanarMpcPlanner a(PlanarMpcSpec(), platform), b(PlanarMpcSpec(), platform);
  PlanarVector x = FarState();
  a.Plan(0.0, x);
  x(2) += 4.0 * M_PI;
  b.Plan(0.0, x);
  EXPECT_LT((a.Wrench(0.0) - b.Wrench(0.0)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(b.plan().states[0](2), 45.0 * kDeg, 1e-12);
}

TEST(PlanarMpc, InputBoxLiesInTheThrusterWrenchSetAndHoldsAlongThePlan) {
  const dynamics::PlanarPlatformModel platform(IdealPlatformSpec());
  const PlanarMpcSpec spec;
  PlanarMpcPlanner planner(spec, platform);
  const Eigen::Vector3d limit = platform.layout().wrench_limit;  // [2 sqrt2, 2 sqrt2, 4 sqrt2 0.15]

  // The box at heading theta: the corners of the force square, rotated into body axes, stay in
  // the (1 - beta) diamond; the box touches it (it is the largest such square); the torque is
  // beta of the limit. Worked values: 0.75 sqrt(2) = 1.0607 N at 0 deg, 1.5 N at 45 deg.
  EXPECT_NEAR(planner.InputBox(0.0)(0), 0.75 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(planner.InputBox(45.0 * kDeg)(0), 1.5, 1e-12);
  EXPECT_NEAR(planner.InputBox(0.3)(2), 0.25 * limit(2), 1e-12);
  for (double heading = -M_PI; heading <= M_PI; heading += 0.1) {
    const Eigen::Vector3d box = planner.InputBox(heading);
    double widest = 0.0;
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const double fx = sx * box(0), fy = sy * box(1);
        const double bx = std::cos(heading) * fx + std::sin(heading) * fy;
        const double by = -std::sin(heading) * fx + std::cos(heading) * fy;
        widest = std::max(widest, std::fabs(bx) + std::fabs(by));
      }
    }
    EXPECT_NEAR(widest, 0.75 * limit(0), 1e-12) << heading;
  }
  // The wrench (1 - beta) diamond vertex + beta torque is realisable by the thrusters without
  // saturation: the PWM allocation of the extreme corner is not scaled down.
  {
    dynamics::PlanarPlatformSpec thrusters = IdealPlatformSpec();
    thrusters.actuation = dynamics::PlanarActuation::kThrusters;
    thrusters.thrusters.min_on_time = 0.0;
    const dynamics::PlanarPlatformModel model(thrusters);
    dynamics::PlanarPlatformState state;
    dynamics::ResetPlanarPlatformState(model, PlanarVector::Zero(), nullptr, &state);
    dynamics::PlanarStepOutput out;
    const Eigen::Vector3d corner(0.75 * limit(0) - 1e-9, 0.0, 0.25 * limit(2) - 1e-9);
    dynamics::StepPlanarPlatform(model, corner, &state, &out);
    EXPECT_FALSE(out.saturated);
    EXPECT_LT((out.realised_wrench_body - corner).cwiseAbs().maxCoeff(), 1e-6);
  }

  // From far away the plan saturates (the test is not vacuous) and never leaves the box.
  planner.Plan(0.0, FarState());
  const Eigen::Vector3d box = planner.InputBox(FarState()(2));
  bool saturated = false;
  for (const Eigen::Vector3d& u : planner.plan().wrenches) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::fabs(u(i)), box(i) * (1.0 + 1e-9));
      saturated = saturated || std::fabs(u(i)) > 0.99 * box(i);
    }
  }
  EXPECT_TRUE(saturated);
}

TEST(PlanarMpc, ReferenceDerivativeMatchesFiniteDifferencesAndThePlan) {
  const dynamics::PlanarPlatformModel platform(IdealPlatformSpec());
  PlanarMpcPlanner planner(PlanarMpcSpec(), platform);
  const double t0 = 3.0;
  planner.Plan(t0, FarState());
  const double dt = planner.spec().stage_dt;
  const double h = 1e-5;
  for (double offset : {0.013, 0.05, 0.37, 1.234, 2.71, 4.96}) {
    const double t = t0 + offset;
    PlanarVector x, xdot, xp, xpd, xm, xmd;
    planner.Reference(t, &x, &xdot);
    planner.Reference(t + h, &xp, &xpd);
    planner.Reference(t - h, &xm, &xmd);
    const PlanarVector fd = (xp - xm) / (2.0 * h);
    EXPECT_LT((fd - xdot).cwiseAbs().maxCoeff(), 1e-8) << "t = " << t;
    // The velocity half of the state is the position half's derivative.
    EXPECT_LT((xdot.head<3>() - x.tail<3>()).cwiseAbs().maxCoeff(), 1e-15);
  }
  // At stage times the reference is the plan state; at stage ends it meets the next stage's
  // start (exact propagation, continuous trajectory).
  for (int k = 0; k < planner.spec().horizon; k += 7) {
    PlanarVector x, xdot;
    planner.Reference(t0 + k * dt, &x, &xdot);
    EXPECT_LT((x - planner.plan().states[k]).cwiseAbs().maxCoeff(), 1e-12) << k;
    planner.Reference(t0 + (k + 1) * dt - 1e-12, &x, &xdot);
    EXPECT_LT((x - planner.plan().states[k + 1]).cwiseAbs().maxCoeff(), 1e-9) << k;
    EXPECT_EQ(planner.Wrench(t0 + (k + 0.5) * dt), planner.plan().wrenches[k]);
  }
}

TEST(PlanarMpc, SaveAndLoadRestoreThePlannerExactly) {
  const dynamics::PlanarPlatformModel platform(IdealPlatformSpec());
  PlanarMpcPlanner planner(PlanarMpcSpec(), platform);
  planner.Plan(0.0, FarState());
  StateWriter writer("planner");
  planner.Save(&writer);
  PlanarMpcPlanner copy(PlanarMpcSpec(), platform);
  StateReader reader(writer.bytes(), "planner");
  copy.Load(&reader);
  reader.Finish();
  PlanarVector x = FarState() * 0.9;
  const QpResult a = planner.Plan(0.1, x);
  const QpResult b = copy.Plan(0.1, x);
  EXPECT_EQ(a.iterations, b.iterations);
  for (int k = 0; k < planner.spec().horizon; ++k) {
    EXPECT_EQ(planner.plan().wrenches[k], copy.plan().wrenches[k]);
  }
}

TEST(PlanarMpc, BadSpecNamesTheField) {
  PlanarMpcSpec spec;
  spec.replan_period = 0.15;
  EXPECT_THAT([&] { ValidatePlanarMpcSpec(spec); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("mpc.replan_period")));
  spec = PlanarMpcSpec();
  spec.torque_fraction = 1.0;
  EXPECT_THAT([&] { ValidatePlanarMpcSpec(spec); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("mpc.torque_fraction")));
  spec = PlanarMpcSpec();
  spec.horizon = 1;
  EXPECT_THAT([&] { ValidatePlanarMpcSpec(spec); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("mpc.horizon")));
}

// Closed loop on the ideal platform (the commanded body wrench is applied exactly, lab effects
// off), re-planning every 0.1 s and applying WrenchBody at the true heading, from 1 m / 45 deg
// at rest. Time bound, derived: the translation needs at least the bang-bang time
// 2 sqrt(d / a_max) = 2 sqrt(1 / 0.106) = 6.1 s with a_max = 0.75 sqrt(2) N / 10 kg (the box at
// heading 0, reached within the first seconds); the unconstrained loop (omega_n = 0.5 rad/s,
// zeta = 0.87) shrinks the error from 1 m to 0.05 m in ln(20) / (zeta omega_n) = 6.9 s. Their
// sum, 13 s, bounds the saturated-then-linear approach; the rotation (omega_n = 1.03 rad/s)
// takes ln(9) / 1.03 = 2.1 s from 45 to 5 deg. Required: stable by 15 s and stable from then on
// until 30 s.
TEST(PlanarMpc, ClosedLoopOnTheIdealPlatformStabilisesInTheDerivedTime) {
  const dynamics::PlanarPlatformModel platform(IdealPlatformSpec());
  PlanarMpcPlanner planner(PlanarMpcSpec(), platform);
  for (double direction_deg : {0.0, 37.0, 90.0, 200.0, 300.0}) {
    for (double heading_deg : {45.0, -45.0}) {
      PlanarVector x0 = PlanarVector::Zero();
      x0(0) = std::cos(direction_deg * kDeg);
      x0(1) = std::sin(direction_deg * kDeg);
      x0(2) = heading_deg * kDeg;
      dynamics::PlanarPlatformState state;
      dynamics::ResetPlanarPlatformState(platform, x0, nullptr, &state);
      planner = PlanarMpcPlanner(PlanarMpcSpec(), platform);
      double first_stable = -1.0;
      bool left_after = false;
      for (int step = 0; step < 300; ++step) {
        const double t = state.time;
        if (planner.ReplanDue(t)) {
          ASSERT_EQ(planner.Plan(t, state.x).status, QpStatus::kSolved) << step;
        }
        dynamics::PlanarStepOutput out;
        dynamics::StepPlanarPlatform(platform, planner.WrenchBody(t, state.x(2)), &state, &out);
        const bool stable = dynamics::IsPlanarStable(platform, state.x);
        if (stable && first_stable < 0.0) first_stable = state.time;
        if (first_stable >= 0.0 && first_stable <= 15.0 && !stable) left_after = true;
      }
      EXPECT_GE(first_stable, 0.0) << direction_deg << " " << heading_deg;
      EXPECT_LE(first_stable, 15.0) << direction_deg << " " << heading_deg;
      EXPECT_FALSE(left_after) << direction_deg << " " << heading_deg;
      // At the end it sits on the target.
      EXPECT_LT(state.x.head<2>().norm(), 1e-3);
      EXPECT_LT(std::fabs(dynamics::WrapAngle(state.x(2))), 1e-3);
      std::printf("start direction %.0f deg, heading %.0f deg: stable at %.1f s\n", direction_deg,
                  heading_deg, first_stable);
    }
  }
  EXPECT_EQ(planner.stats().failures, 0);
}

}  // namespace
}  // namespace sloshdock::mpc
