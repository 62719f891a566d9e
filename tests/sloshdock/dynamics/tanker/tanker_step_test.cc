// One tanker control step through the real thrusters: the impulse delivered equals the
// realised wrench, slosh loads balance the hub, failures are reported.
#include "sloshdock/dynamics/tanker/tanker_step.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/math/rotation.h"
#include "tanker_test_support.h"

namespace sloshdock::dynamics {
namespace {

TEST(TankerStep, ThrusterImpulseChangesMomentumByTheRealisedForce) {
  TankerSpec spec = testing::TestTankerSpec(0.5);
  spec.actuation = ActuationKind::kThrusters;
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;
  state.q_rsw_body = math::QuatFromAxisAngle(Eigen::Vector3d(1, 1, 0), 0.4);
  state.pendulum_direction_body = Eigen::Vector3d(-0.9, 0.3, 0.1).normalized();
  TankerWrench command;
  command << 7.0, -3.0, 2.5, 0.5, -1.0, 0.8;
  const TankerInvariants before = ComputeTankerInvariants(model, state);
  TankerStepOutput out;
  StepTanker(model, command, &state, &out);
  const TankerInvariants after = ComputeTankerInvariants(model, state);
  // Thrust is fixed in the body, which turns a little during the step, so the momentum change
  // in RSW matches the realised force only up to that small rotation angle.
  EXPECT_FALSE(out.pwm.saturated);
  EXPECT_LT((out.pwm.realised - command).norm(), 0.1);  // only minimum-impulse rounding
  const Eigen::Vector3d expected_change =
      state.q_rsw_body.toRotationMatrix() * out.pwm.realised.head<3>() * spec.integrator.control_step;
  const double turned = math::AttitudeErrorAngle(
      math::QuatFromAxisAngle(Eigen::Vector3d(1, 1, 0), 0.4), state.q_rsw_body);
  EXPECT_LT((after.linear_momentum - before.linear_momentum - expected_change).norm(),
            2.0 * turned * expected_change.norm() + 1e-9);
  // Impulse spent is the sum of the on-times at full thrust.
  EXPECT_NEAR(out.pwm.impulse, spec.thrusters.max_thrust * out.pwm.on_time.sum(), 1e-12);
  EXPECT_GT(out.substeps, 10);  // the step was split at the switching instants
  EXPECT_TRUE(out.state_finite);
  EXPECT_DOUBLE_EQ(state.time, 1.0);
}

TEST(TankerStep, PureForceWithoutRotationIsExactPerStep) {
  // Rigid liquid at the dry CoM and no rotation: the momentum change is exactly F dt in RSW.
  TankerSpec spec = testing::TestTankerSpec(0.5);
  spec.actuation = ActuationKind::kThrusters;
  spec.slosh.model = SloshModelKind::kRigid;
  spec.body.tank_offset = Eigen::Vector3d::Zero();
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;
  TankerWrench command = TankerWrench::Zero();
  command.head<3>() << 12.0, -4.0, 6.0;
  const TankerInvariants before = ComputeTankerInvariants(model, state);
  TankerStepOutput out;
  StepTanker(model, command, &state, &out);
  const TankerInvariants after = ComputeTankerInvariants(model, state);
  EXPECT_LT((after.linear_momentum - before.linear_momentum - out.pwm.realised.head<3>()).norm(),
            1e-12);
  EXPECT_LT(state.w_body.norm(), 1e-15);
}

TEST(TankerStep, SaturatedCommandsAreFlaggedAndScaledAlongTheirDirection) {
  TankerSpec spec = testing::TestTankerSpec(0.5);
  spec.actuation = ActuationKind::kThrusters;
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;
  TankerWrench action = TankerWrench::Ones();
  const TankerWrench command = TankerWrenchFromAction(model, action);
  TankerStepOutput out;
  StepTanker(model, command, &state, &out);
  EXPECT_TRUE(out.pwm.saturated);
  EXPECT_NEAR(out.pwm.realised.normalized().dot(command.normalized()), 1.0, 1e-12);
  EXPECT_LT(out.pwm.realised.norm(), command.norm());
}

TEST(TankerStep, SloshLoadsAreTheReactionOfTheSloshMass) {
  // Under constant thrust with the pendulum at rest at equilibrium, the hinge must pull the
  // slosh mass along with the hub: f_s = -m1 a.
  TankerSpec spec = testing::TestTankerSpec(0.5);
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;  // pendulum along -x: the equilibrium for +x thrust
  TankerWrench command = TankerWrench::Zero();
  command(0) = 20.0;
  TankerStepOutput out;
  StepTanker(model, command, &state, &out);
  const double a = 20.0 / model.total_mass;
  EXPECT_NEAR(out.slosh_end.force_body.x(), -model.slosh.slosh_mass * a, 1e-9);
  EXPECT_NEAR(out.slosh_end.force_body.tail<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.slosh_mean.force_body.x(), -model.slosh.slosh_mass * a, 1e-9);
  // Its moment about the dry CoM: the force acts on the x axis (b along x), so none.
  EXPECT_LT(out.slosh_end.torque_body.norm(), 1e-9);
  // A rigid liquid has no slosh mass and no slosh loads.
  spec.slosh.model = SloshModelKind::kRigid;
  const TankerModel rigid = BuildTankerModel(spec);
  TankerState rigid_state;
  StepTanker(rigid, command, &rigid_state, &out);
  EXPECT_EQ(out.slosh_end.force_body.norm(), 0.0);
}

TEST(TankerStep, NonFiniteStateIsReportedAndTheStateKept) {
  TankerSpec spec = testing::TestTankerSpec(0.5);
  const TankerModel model = BuildTankerModel(spec);
  TankerState state;
  state.r_rsw.x() = std::nan("");
  const TankerState before = state;
  TankerStepOutput out;
  StepTanker(model, TankerWrench::Zero(), &state, &out);
  EXPECT_FALSE(out.state_finite);
  EXPECT_EQ(state.time, before.time);
}

TEST(TankerStep, SameInputsGiveBitIdenticalResults) {
  const TankerModel model = BuildTankerModel(testing::TestTankerSpec(0.3, OrbitModelKind::kClohessyWiltshire));
  TankerWrench command;
  command << 5.0, 1.0, -2.0, 0.3, 0.2, -0.1;
  TankerState a, b;
  a.pendulum_direction_body = b.pendulum_direction_body = Eigen::Vector3d(-0.8, 0.6, 0.0);
  testing::RunConstantCommand(model, command, 100, &a, nullptr);
  testing::RunConstantCommand(model, command, 100, &b, nullptr);
  EXPECT_EQ(PackTankerState(a), PackTankerState(b));
}

}  // namespace
}  // namespace sloshdock::dynamics
