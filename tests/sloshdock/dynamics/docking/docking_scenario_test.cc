// The docking scenario's geometry, constraint checks, success test and initial states.
#include "sloshdock/dynamics/docking/docking_scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {
namespace {

constexpr double kDegree = M_PI / 180.0;

TankerState DockedState(const DockingScenarioSpec& spec, double n) {
  TankerState s;
  s.r_rsw = DockedPosition(spec);
  s.q_rsw_body = DockingAttitude();
  s.w_body = RswHoldingRate(s.q_rsw_body, n);
  return s;
}

TEST(DockingScenario, DockedPositionPutsThePortsTogether) {
  const DockingScenarioSpec spec;
  const TankerState s = DockedState(spec, 1e-3);
  EXPECT_LT((ChaserPortPosition(spec, s) - spec.target_port).norm(), 1e-15);
  // Body +x points along +S, toward the target.
  EXPECT_LT((DockingAttitude() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  const DockingErrors e = ComputeDockingErrors(spec, s, 1e-3);
  EXPECT_LT(e.position, 1e-15);
  EXPECT_LT(e.rate, 1e-18);
  EXPECT_LT(std::fabs(e.port_s_gap), 1e-15);
  EXPECT_TRUE(PortPlaneReached(e));
  EXPECT_TRUE(ContactWithinTolerances(spec, e));
}

TEST(DockingScenario, ContactTolerancesAreEachEnforced) {
  const DockingScenarioSpec spec;
  DockingErrors good;
  good.lateral_misalignment = 0.04;
  good.closing_speed = 0.015;
  good.lateral_speed = 0.008;
  good.attitude = 0.4 * kDegree;
  good.rate = 0.04 * kDegree;
  EXPECT_TRUE(ContactWithinTolerances(spec, good));
  DockingErrors e = good;
  e.lateral_misalignment = 0.06;
  EXPECT_FALSE(ContactWithinTolerances(spec, e));
  e = good;
  e.closing_speed = 0.03;
  EXPECT_FALSE(ContactWithinTolerances(spec, e));
  e = good;
  e.lateral_speed = 0.012;
  EXPECT_FALSE(ContactWithinTolerances(spec, e));
  e = good;
  e.attitude = 0.6 * kDegree;
  EXPECT_FALSE(ContactWithinTolerances(spec, e));
  e = good;
  e.rate = 0.06 * kDegree;
  EXPECT_FALSE(ContactWithinTolerances(spec, e));
}

TEST(DockingScenario, PortVelocityIncludesTheRotation) {
  // Turning about body z (= W) at the docking attitude swings the port (1 m ahead on body x,
  // i.e. along +S) sideways along -R at w x r.
  const DockingScenarioSpec spec;
  const double n = 1e-3;
  TankerState s = DockedState(spec, n);
  s.v_rsw = Eigen::Vector3d(0.0, 0.01, 0.0);
  s.w_body += Eigen::Vector3d(0.0, 0.0, 0.02);
  const DockingErrors e = ComputeDockingErrors(spec, s, n);
  EXPECT_NEAR(e.closing_speed, 0.01, 1e-15);
  EXPECT_NEAR(e.lateral_speed, 0.02 * spec.chaser_port.x(), 1e-15);
}

TEST(DockingScenario, ConstraintViolationsAreMeasuredInMetres) {
  const DockingScenarioSpec spec;
  TankerState s;
  s.r_rsw = Eigen::Vector3d(0, -50, 0);
  EXPECT_EQ(ComputeDockingViolation(spec, s).Max(), 0.0);
  s.r_rsw = Eigen::Vector3d(61.5, -50, 0);
  EXPECT_NEAR(ComputeDockingViolation(spec, s).zone, 1.5, 1e-12);
  // Inside the sphere beside the target: depth into the sphere.
  s.r_rsw = Eigen::Vector3d(6, 0, 0);
  EXPECT_NEAR(ComputeDockingViolation(spec, s).keep_out, 4.0, 1e-12);
  // Inside the sphere but inside the corridor: allowed.
  s.r_rsw = Eigen::Vector3d(1.0, -8.0, 0);
  EXPECT_TRUE(InsideCorridor(spec, s.r_rsw));
  EXPECT_EQ(ComputeDockingViolation(spec, s).keep_out, 0.0);
  // Just outside the cone's wall.
  const double depth = 6.5;
  s.r_rsw = Eigen::Vector3d(depth * std::tan(20 * kDegree) + 0.01, -1.5 - depth, 0);
  EXPECT_FALSE(InsideCorridor(spec, s.r_rsw));
  // Speed limit 0.05 + 0.01 d inside the sphere.
  s.r_rsw = Eigen::Vector3d(0, -6.5, 0);
  const double limit = 0.05 + 0.01 * 5.0;
  s.v_rsw = Eigen::Vector3d(0, limit + 0.02, 0);
  EXPECT_NEAR(ComputeDockingViolation(spec, s).speed, 0.02, 1e-12);
  s.v_rsw = Eigen::Vector3d(0, limit - 0.001, 0);
  EXPECT_EQ(ComputeDockingViolation(spec, s).speed, 0.0);
}

TEST(DockingScenario, InitialStatesFollowTheirRangesAndSeeds) {
  const DockingScenarioSpec spec;
  const double n = 1.0831e-3;
  Rng rng(4);
  double largest_attitude = 0.0;
  for (int i = 0; i < 500; ++i) {
    const TankerState s = SampleDockingInitialState(spec, n, &rng);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(s.r_rsw(a), spec.start_min(a));
      EXPECT_LE(s.r_rsw(a), spec.start_max(a));
      EXPECT_LE(std::fabs(s.v_rsw(a)), spec.start_speed_per_axis);
    }
    const double attitude = math::AttitudeErrorAngle(DockingAttitude(), s.q_rsw_body);
    EXPECT_LE(attitude, spec.start_attitude_error_deg * kDegree + 1e-12);
    largest_attitude = std::max(largest_attitude, attitude);
    const Eigen::Vector3d relative = BodyRateRelativeToRsw(s.q_rsw_body.toRotationMatrix(), s.w_body, n);
    EXPECT_LE(relative.cwiseAbs().maxCoeff(), spec.start_rate_deg * kDegree + 1e-12);
    EXPECT_LE(std::acos(-s.pendulum_direction_body.x()), spec.start_pendulum_deg * kDegree + 1e-12);
    EXPECT_NEAR(s.pendulum_rate_body.dot(s.pendulum_direction_body), 0.0, 1e-15);
  }
  EXPECT_GT(largest_attitude, 0.9 * spec.start_attitude_error_deg * kDegree);
  Rng a(9), b(9);
  EXPECT_EQ(PackTankerState(SampleDockingInitialState(spec, n, &a)),
            PackTankerState(SampleDockingInitialState(spec, n, &b)));
}

TEST(DockingScenario, BadScenarioValuesNameTheField) {
  DockingScenarioSpec spec;
  spec.corridor_half_angle_deg = 95;
  EXPECT_THAT([&] { ValidateDockingScenarioSpec(spec); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("scenario.corridor_half_angle_deg")));
  spec = DockingScenarioSpec();
  spec.zone_max.x() = -70;
  EXPECT_THAT([&] { ValidateDockingScenarioSpec(spec); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("scenario.zone_max[0]")));
  // The YAML writer and reader agree.
  spec = DockingScenarioSpec();
  spec.keep_out_radius = 12.5;
  const ConfigNode root = ConfigNode::Parse(DockingScenarioSpecToYaml(spec), "t");
  DockingScenarioSpec back;
  ReadDockingScenarioSpec(root, &back);
  EXPECT_NO_THROW(root.RequireAllKeysUsed());
  EXPECT_EQ(DockingScenarioSpecToYaml(back), DockingScenarioSpecToYaml(spec));
}

}  // namespace
}  // namespace sloshdock::dynamics
