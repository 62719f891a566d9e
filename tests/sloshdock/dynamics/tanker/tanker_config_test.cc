// Tanker YAML: keys reach the spec and state, `auto` works, the resolved YAML reads back to
// the same spec, bad values name their field.
#include "sloshdock/dynamics/tanker/tanker_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/command_schedule.h"

namespace sloshdock::dynamics {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(TankerConfig, ReadsSpecAndInitialState) {
  const ConfigNode root = ConfigNode::Parse(R"(
orbit: {altitude: 500000, model: two_body}
tanker: {dry_mass: 300, tank_offset: [-0.4, 0, 0]}
tank: {fill: 0.3, slosh_model: frozen, damping_ratio: 0.05, damping_reference_acceleration: auto}
thrusters: {max_thrust: 5, min_impulse_policy: exact}
simulation: {control_step: 0.5, max_substep: 0.05, actuation: ideal}
initial_state:
  position: [1, -50, 2]
  attitude_axis_angle_deg: [0, 0, 1, 90]
  body_rate_deg: [0, 0, 1]
  pendulum_direction: [0, 2, 0]
  pendulum_relative_rate_deg: [0, 5, 3]
)", "t");
  TankerSpec spec;
  ReadTankerSpec(root, &spec);
  TankerState state;
  ReadTankerInitialState(root, &state);
  EXPECT_NO_THROW(root.RequireAllKeysUsed());
  EXPECT_EQ(spec.orbit.model, OrbitModelKind::kTwoBody);
  EXPECT_EQ(spec.orbit.altitude, 500000);
  EXPECT_EQ(spec.body.dry_mass, 300);
  EXPECT_EQ(spec.slosh.model, SloshModelKind::kFrozen);
  EXPECT_EQ(spec.slosh.damping_ratio, 0.05);
  EXPECT_LT(spec.slosh.damping_reference_acceleration, 0.0);
  EXPECT_EQ(spec.thrusters.min_impulse_policy, MinImpulsePolicy::kExact);
  EXPECT_EQ(spec.actuation, ActuationKind::kIdeal);
  EXPECT_EQ(state.r_rsw, Eigen::Vector3d(1, -50, 2));
  EXPECT_LT((state.q_rsw_body * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_NEAR(state.w_body.z(), M_PI / 180.0, 1e-15);
  EXPECT_EQ(state.pendulum_direction_body, Eigen::Vector3d(0, 1, 0));
  // The relative rate keeps only its part perpendicular to the rod, and the rod rate is
  // perpendicular to the rod.
  EXPECT_NEAR((state.pendulum_rate_body - state.w_body).y(), 0.0, 1e-15);
  EXPECT_NEAR(state.pendulum_rate_body.dot(state.pendulum_direction_body), 0.0, 1e-15);
}

TEST(TankerConfig, ResolvedYamlReadsBackToTheSameSpec) {
  TankerSpec spec;
  spec.slosh.fill = 0.7;
  spec.slosh.damping_ratio = 0.02;
  spec.body.dry_inertia = Eigen::Vector3d(90, 110, 160);
  spec.thrusters.arm = 0.4;
  spec.integrator.max_substep = 0.05;
  const ConfigNode root = ConfigNode::Parse(TankerSpecToYaml(spec), "resolved");
  TankerSpec back;
  ReadTankerSpec(root, &back);
  EXPECT_NO_THROW(root.RequireAllKeysUsed());
  EXPECT_EQ(TankerSpecToYaml(back), TankerSpecToYaml(spec));
  EXPECT_EQ(back.slosh.fill, 0.7);
  EXPECT_EQ(back.body.dry_inertia, spec.body.dry_inertia);
}

TEST(TankerConfig, BadValuesNameTheirField) {
  TankerSpec spec;
  TankerState state;
  EXPECT_THAT([&] { ReadTankerSpec(ConfigNode::Parse("tank: {damping_ratio: lots}", "t"), &spec); },
              ThrowsMessage<InputError>(HasSubstr("'tank.damping_ratio' = 'lots'")));
  EXPECT_THAT([&] { ReadTankerSpec(ConfigNode::Parse("orbit: {model: kepler}", "t"), &spec); },
              ThrowsMessage<InputError>(HasSubstr("'orbit.model' = 'kepler'")));
  EXPECT_THAT(
      [&] { ReadTankerInitialState(ConfigNode::Parse("initial_state: {attitude_quaternion: [1, 1, 0, 0]}", "t"), &state); },
      ThrowsMessage<InputError>(HasSubstr("initial_state.attitude_quaternion (norm)")));
  EXPECT_THAT(
      [&] { ReadTankerInitialState(ConfigNode::Parse("initial_state: {pendulum_direction: [0, 0, 0]}", "t"), &state); },
      ThrowsMessage<InputError>(HasSubstr("initial_state.pendulum_direction")));
  // Combinations are checked when the model is built.
  TankerSpec inertia;
  inertia.body.dry_inertia = Eigen::Vector3d(10, 10, 100);
  EXPECT_THAT([&] { BuildTankerModel(inertia); },
              ThrowsMessage<InputError>(HasSubstr("tanker.dry_inertia[2]")));
  TankerSpec substep;
  substep.integrator.max_substep = 2.0;
  EXPECT_THAT([&] { BuildTankerModel(substep); },
              ThrowsMessage<InputError>(HasSubstr("simulation.max_substep")));
  TankerSpec bit;
  bit.thrusters.min_on_time = 2.0;
  EXPECT_THAT([&] { BuildTankerModel(bit); },
              ThrowsMessage<InputError>(HasSubstr("thrusters.min_on_time")));
}

TEST(CommandSchedule, ActiveSegmentsAddAndActionsScale) {
  const ConfigNode root = ConfigNode::Parse(R"(
commands:
  - {start: 0, end: 10, action: [0.5, 0, 0]}
  - {start: 5, end: 6, wrench: [0, 1, 0.2]}
)", "t");
  const CommandSchedule schedule = CommandSchedule::Read(root, "commands", 3);
  EXPECT_NO_THROW(root.RequireAllKeysUsed());
  const Eigen::VectorXd limits = Eigen::Vector3d(2, 2, 0.5);
  EXPECT_EQ(schedule.WrenchAt(1.0, limits), Eigen::VectorXd(Eigen::Vector3d(1, 0, 0)));
  EXPECT_EQ(schedule.WrenchAt(5.5, limits), Eigen::VectorXd(Eigen::Vector3d(1, 1, 0.2)));
  EXPECT_EQ(schedule.WrenchAt(10.0, limits), Eigen::VectorXd(Eigen::Vector3d::Zero()));
  EXPECT_THAT([] { CommandSchedule::Read(ConfigNode::Parse("commands:\n  - {start: 0, end: 1}\n", "t"), "commands", 3); },
              ThrowsMessage<InputError>(HasSubstr("exactly one of action or wrench")));
  EXPECT_THAT([] { CommandSchedule::Read(ConfigNode::Parse("commands:\n  - {start: 0, end: 1, wrench: [1, 2]}\n", "t"), "commands", 3); },
              ThrowsMessage<InputError>(HasSubstr("'commands[0].wrench' has 2 entries")));
}

}  // namespace
}  // namespace sloshdock::dynamics
