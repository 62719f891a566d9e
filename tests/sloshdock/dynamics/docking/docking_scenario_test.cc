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
  EXPECT_TRUE(ContactWithinEnvelope(spec.capture, e));
  EXPECT_TRUE(ContactWithinEnvelope(spec.precision, e));
}

// Each bound of an envelope on its own decides, just inside passes and just outside fails.
void ExpectEveryBoundEnforced(const ContactEnvelope& envelope) {
  DockingErrors inside;
  inside.lateral_misalignment = 0.99 * envelope.lateral_misalignment;
  inside.closing_speed = 0.99 * envelope.closing_speed;
  inside.lateral_speed = 0.99 * envelope.lateral_speed;
  inside.attitude = 0.99 * envelope.attitude_deg * kDegree;
  inside.rate = 0.99 * envelope.rate_deg * kDegree;
  EXPECT_TRUE(ContactWithinEnvelope(envelope, inside));
  DockingErrors e = inside;
  e.lateral_misalignment = 1.01 * envelope.lateral_misalignment;
  EXPECT_FALSE(ContactWithinEnvelope(envelope, e));
  e = inside;
  e.closing_speed = 1.01 * envelope.closing_speed;
  EXPECT_FALSE(ContactWithinEnvelope(envelope, e));
  e = inside;
  e.lateral_speed = 1.01 * envelope.lateral_speed;
  EXPECT_FALSE(ContactWithinEnvelope(envelope, e));
  e = inside;
  e.attitude = 1.01 * envelope.attitude_deg * kDegree;
  EXPECT_FALSE(ContactWithinEnvelope(envelope, e));
  e = inside;
  e.rate = 1.01 * envelope.rate_deg * kDegree;
  EXPECT_FALSE(ContactWithinEnvelope(envelope, e));
}

TEST(DockingScenario, BothContactEnvelopesEnforceEveryBound) {
  const DockingScenarioSpec spec;
  ExpectEveryBoundEnforced(spec.capture);
  ExpectEveryBoundEnforced(spec.precision);
  // The defaults of docs/physics.md 5: IDSS capture, and the stricter precision envelope.
  EXPECT_EQ(spec.capture.lateral_misalignment, 0.10);
  EXPECT_EQ(spec.capture.closing_speed, 0.10);
  EXPECT_EQ(spec.capture.lateral_speed, 0.04);
  EXPECT_EQ(spec.capture.attitude_deg, 4.0);
  EXPECT_EQ(spec.capture.rate_deg, 0.2);
  EXPECT_EQ(spec.precision.lateral_misalignment, 0.05);
  EXPECT_EQ(spec.precision.closing_speed, 0.02);
  EXPECT_EQ(spec.precision.lateral_speed, 0.01);
  EXPECT_EQ(spec.precision.attitude_deg, 0.5);
  EXPECT_EQ(spec.precision.rate_deg, 0.05);
  // A contact the IDSS mechanism captures but outside the precision envelope.
  DockingErrors e;
  e.lateral_misalignment = 0.07;
  e.closing_speed = 0.05;
  EXPECT_TRUE(ContactWithinEnvelope(spec.capture, e));
  EXPECT_FALSE(ContactWithinEnvelope(spec.precision, e));
}

TEST(DockingScenario, EnvelopeBoundsAreConfigurableAndOldKeysAreRefused) {
  DockingScenarioSpec spec;
  ReadDockingScenarioSpec(ConfigNode::Parse("scenario:\n  capture_closing_speed: 0.08\n"
                                            "  precision_attitude_deg: 1.0\n", "t"), &spec);
  EXPECT_EQ(spec.capture.closing_speed, 0.08);
  EXPECT_EQ(spec.precision.attitude_deg, 1.0);
  for (const char* quantity :
       {"lateral_misalignment", "closing_speed", "lateral_speed", "attitude_deg", "rate_deg"}) {
    const std::string yaml = std::string("scenario:\n  success_") + quantity + ": 0.05\n";
    DockingScenarioSpec old;
    try {
      ReadDockingScenarioSpec(ConfigNode::Parse(yaml, "old.yaml"), &old);
      ADD_FAILURE() << "old key success_" << quantity << " was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_THAT(message, ::testing::HasSubstr(std::string("success_") + quantity));
      EXPECT_THAT(message, ::testing::HasSubstr(std::string("scenario.capture_") + quantity));
      EXPECT_THAT(message, ::testing::HasSubstr(std::string("scenario.precision_") + quantity));
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  spec = DockingScenarioSpec();
  spec.precision.rate_deg = -1.0;
  EXPECT_THAT([&] { ValidateDockingScenarioSpec(spec); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("scenario.precision_rate_deg")));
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
  // The default start region keeps 1 m from every zone boundary (docs/physics.md 5).
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(spec.start_min(a), spec.zone_min(a) + 1.0);
    EXPECT_LE(spec.start_max(a), spec.zone_max(a) - 1.0);
  }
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
