#include "sloshdock/dynamics/thrusters/thruster_layout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/thrusters/pwm_allocation.h"

namespace sloshdock::dynamics {
namespace {

using ::testing::HasSubstr;

ThrusterSpec TankerSpec() {
  ThrusterSpec spec;
  spec.max_thrust = 10.0;
  spec.arm = 0.5;
  spec.min_on_time = 0.01;
  return spec;
}

ThrusterSpec PlanarSpec() {
  ThrusterSpec spec;
  spec.max_thrust = 1.0;
  spec.arm = 0.15;
  spec.min_on_time = 0.01;
  return spec;
}

// Column i must be [F e; p x F e] rebuilt from the stored position and direction.
template <int kDim, int kThrusters>
void ExpectInfluenceFromGeometry(const ThrusterLayout<kDim, kThrusters>& layout) {
  const double thrust = layout.spec.max_thrust;
  for (int i = 0; i < kThrusters; ++i) {
    const Eigen::Vector3d p = layout.position.col(i);
    const Eigen::Vector3d e = layout.direction.col(i);
    EXPECT_NEAR(e.norm(), 1.0, 1e-15) << "thruster " << i;
    const Eigen::Vector3d force = thrust * e;
    const Eigen::Vector3d torque = p.cross(force);
    Eigen::Matrix<double, kDim, 1> expected;
    if constexpr (kDim == 6) {
      expected << force, torque;
    } else {
      expected << force.x(), force.y(), torque.z();
      EXPECT_EQ(p.z(), 0.0);
      EXPECT_EQ(e.z(), 0.0);
      EXPECT_EQ(force.z(), 0.0);
    }
    EXPECT_LE((layout.influence.col(i) - expected).cwiseAbs().maxCoeff(), 1e-14 * thrust)
        << "thruster " << i;
  }
}

// Every thruster has a distinct partner at the same position firing the other way, and the
// two columns cancel exactly.
template <int kDim, int kThrusters>
void ExpectOppositePairs(const ThrusterLayout<kDim, kThrusters>& layout) {
  for (int i = 0; i < kThrusters; ++i) {
    const int j = layout.opposite[i];
    ASSERT_GE(j, 0);
    ASSERT_LT(j, kThrusters);
    EXPECT_NE(i, j);
    EXPECT_EQ(layout.opposite[j], i);
    EXPECT_LE((layout.influence.col(i) + layout.influence.col(j)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LE((layout.position.col(i) - layout.position.col(j)).norm(), 1e-15);
    EXPECT_LE((layout.direction.col(i) + layout.direction.col(j)).norm(), 1e-15);
  }
}

// Commanding +-limit along one axis alone is realised exactly without saturation, and 1e-9
// more is saturated back to the limit.
template <int kDim, int kThrusters>
void ExpectWrenchLimitsAchieved(const ThrusterLayout<kDim, kThrusters>& layout, double dt) {
  using Wrench = typename ThrusterLayout<kDim, kThrusters>::Wrench;
  for (int axis = 0; axis < kDim; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const Wrench command = sign * layout.wrench_limit(axis) * Wrench::Unit(axis);
      PwmCommand<kDim, kThrusters> pwm;
      AllocatePwm(layout, command, dt, &pwm);
      EXPECT_FALSE(pwm.saturated) << "axis " << axis;
      EXPECT_LE(((pwm.realised - command).array() / layout.wrench_limit.array()).abs().maxCoeff(),
                1e-12)
          << "axis " << axis;
      // At the limit, the thrusters used are fully on.
      for (int i = 0; i < kThrusters; ++i) {
        const double t = pwm.on_time(i);
        EXPECT_TRUE(t == 0.0 || std::fabs(t - dt) <= 1e-12 * dt) << "axis " << axis << " t " << t;
      }

      const Wrench beyond = (1.0 + 1e-9) * command;
      AllocatePwm(layout, beyond, dt, &pwm);
      EXPECT_TRUE(pwm.saturated) << "axis " << axis;
      EXPECT_LE(((pwm.realised - command).array() / layout.wrench_limit.array()).abs().maxCoeff(),
                1e-12);
    }
  }
}

TEST(ThrusterLayoutTest, TankerGeometryMatchesPhysicsSection3) {
  const TankerThrusterLayout layout = MakeTankerThrusterLayout(TankerSpec());
  const double d = 0.5;
  // x-firing at (0, +-d, 0), y-firing at (0, 0, +-d), z-firing at (+-d, 0, 0); two per direction.
  for (int i = 0; i < 12; ++i) {
    const int axis = i / 4;
    const int offset_axis = (axis + 1) % 3;
    const Eigen::Vector3d e = layout.direction.col(i);
    const Eigen::Vector3d p = layout.position.col(i);
    EXPECT_EQ(std::fabs(e(axis)), 1.0);
    EXPECT_EQ(e.norm(), 1.0);
    EXPECT_EQ(std::fabs(p(offset_axis)), d);
    EXPECT_EQ(p.norm(), d);
  }
  int per_direction[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 12; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      if (layout.direction(axis, i) > 0.5) ++per_direction[2 * axis];
      if (layout.direction(axis, i) < -0.5) ++per_direction[2 * axis + 1];
    }
  }
  for (int k = 0; k < 6; ++k) EXPECT_EQ(per_direction[k], 2);
  ExpectInfluenceFromGeometry(layout);
}

TEST(ThrusterLayoutTest, TankerDecouplesIntoThreeForceTorqueGroups) {
  const TankerThrusterLayout layout = MakeTankerThrusterLayout(TankerSpec());
  // Force axis a couples only with torque axis (a + 2) % 3: (Fx, Mz), (Fy, Mx), (Fz, My).
  for (int i = 0; i < 12; ++i) {
    const int axis = i / 4;
    const int torque_row = 3 + (axis + 2) % 3;
    for (int row = 0; row < 6; ++row) {
      const double value = layout.influence(row, i);
      if (row == axis) {
        EXPECT_EQ(std::fabs(value), 10.0);
      } else if (row == torque_row) {
        EXPECT_EQ(std::fabs(value), 5.0);
      } else {
        EXPECT_EQ(value, 0.0) << "row " << row << " thruster " << i;
      }
    }
  }
  // Firing both thrusters of one direction gives pure force; crossed ones pure torque.
  const Eigen::Matrix<double, 6, 1> pure_force = layout.influence.col(0) + layout.influence.col(1);
  EXPECT_NEAR(pure_force(0), 20.0, 1e-14);
  EXPECT_NEAR(pure_force.tail<3>().norm(), 0.0, 1e-14);
  const Eigen::Matrix<double, 6, 1> pure_torque = layout.influence.col(0) + layout.influence.col(3);
  EXPECT_NEAR(pure_torque.head<3>().norm(), 0.0, 1e-14);
  EXPECT_NEAR(std::fabs(pure_torque(5)), 10.0, 1e-14);
}

TEST(ThrusterLayoutTest, PlanarGeometryMatchesPhysicsSection6) {
  const PlanarThrusterLayout layout = MakePlanarThrusterLayout(PlanarSpec());
  const double d = 0.15;
  int counter_clockwise = 0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = layout.position.col(i);
    const Eigen::Vector3d e = layout.direction.col(i);
    // Corners of the 0.3 m square, firing tangentially.
    EXPECT_NEAR(std::fabs(p.x()), d, 1e-15);
    EXPECT_NEAR(std::fabs(p.y()), d, 1e-15);
    EXPECT_NEAR(p.dot(e), 0.0, 1e-15);
    // Torque magnitude = thrust * lever arm sqrt(2) d.
    EXPECT_NEAR(std::fabs(layout.influence(2, i)), std::sqrt(2.0) * d, 1e-15);
    if (layout.influence(2, i) > 0.0) ++counter_clockwise;
  }
  EXPECT_EQ(counter_clockwise, 4);
  ExpectInfluenceFromGeometry(layout);
}

TEST(ThrusterLayoutTest, OppositePairsExist) {
  ExpectOppositePairs(MakeTankerThrusterLayout(TankerSpec()));
  ExpectOppositePairs(MakePlanarThrusterLayout(PlanarSpec()));
}

TEST(ThrusterLayoutTest, WrenchLimitsFollowFromGeometry) {
  const TankerThrusterLayout tanker = MakeTankerThrusterLayout(TankerSpec());
  Eigen::Matrix<double, 6, 1> tanker_expected;
  tanker_expected << 20.0, 20.0, 20.0, 10.0, 10.0, 10.0;
  EXPECT_LE((tanker.wrench_limit - tanker_expected).cwiseAbs().maxCoeff(), 1e-14);

  const PlanarThrusterLayout planar = MakePlanarThrusterLayout(PlanarSpec());
  // Four corners push with cos 45 deg each; four counter-clockwise at sqrt(2) * 0.15 m.
  const Eigen::Vector3d planar_expected(4.0 / std::sqrt(2.0), 4.0 / std::sqrt(2.0),
                                        4.0 * std::sqrt(2.0) * 0.15);
  EXPECT_LE((planar.wrench_limit - planar_expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ThrusterLayoutTest, WrenchLimitsAreAchievedExactlyByTheAllocation) {
  ExpectWrenchLimitsAchieved(MakeTankerThrusterLayout(TankerSpec()), 1.0);
  ExpectWrenchLimitsAchieved(MakePlanarThrusterLayout(PlanarSpec()), 0.1);
}

TEST(ThrusterLayoutTest, ValidateRejectsNegativeThrust) {
  ThrusterSpec spec = TankerSpec();
  spec.max_thrust = -1.0;
  try {
    ValidateThrusterSpec(spec, "thrusters");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("field 'thrusters.max_thrust' = -1 is out of range"));
    EXPECT_THAT(error.what(), HasSubstr("allowed > 0"));
  }
}

TEST(ThrusterLayoutTest, ValidateRejectsNanArm) {
  ThrusterSpec spec = TankerSpec();
  spec.arm = std::numeric_limits<double>::quiet_NaN();
  try {
    ValidateThrusterSpec(spec, "tanker.thrusters");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("field 'tanker.thrusters.arm' = nan"));
    EXPECT_THAT(error.what(), HasSubstr("allowed > 0"));
  }
}

TEST(ThrusterLayoutTest, ValidateRejectsNegativeMinOnTime) {
  ThrusterSpec spec = TankerSpec();
  spec.min_on_time = -0.01;
  try {
    ValidateThrusterSpec(spec, "thrusters");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("field 'thrusters.min_on_time' = -0.01"));
    EXPECT_THAT(error.what(), HasSubstr("allowed >= 0"));
  }
}

TEST(ThrusterLayoutTest, ValidateAcceptsGoodSpecsIncludingZeroMinOnTime) {
  ThrusterSpec spec = TankerSpec();
  EXPECT_NO_THROW(ValidateThrusterSpec(spec, "thrusters"));
  spec.min_on_time = 0.0;
  EXPECT_NO_THROW(ValidateThrusterSpec(spec, "thrusters"));
  spec.max_thrust = 0.0;
  EXPECT_THROW(ValidateThrusterSpec(spec, "thrusters"), InputError);
}

TEST(ThrusterLayoutTest, MinImpulsePolicyParsesAndPrints) {
  EXPECT_EQ(ParseMinImpulsePolicy("f", "round"), MinImpulsePolicy::kRound);
  EXPECT_EQ(ParseMinImpulsePolicy("f", "exact"), MinImpulsePolicy::kExact);
  for (const MinImpulsePolicy policy : {MinImpulsePolicy::kRound, MinImpulsePolicy::kExact}) {
    EXPECT_EQ(ParseMinImpulsePolicy("f", ToString(policy)), policy);
  }
  try {
    ParseMinImpulsePolicy("thrusters.min_impulse_policy", "nearest");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("'thrusters.min_impulse_policy' = 'nearest'"));
    EXPECT_THAT(error.what(), HasSubstr("round, exact"));
  }
}

}  // namespace
}  // namespace sloshdock::dynamics
