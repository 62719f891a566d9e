// Translational dynamics against closed forms: the CW state transition matrix (docs/physics.md 2)
// and, for the nonlinear model, an independent inertial two-body propagation.
#include "sloshdock/dynamics/orbit/orbit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../tanker/tanker_test_support.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/rk4.h"

namespace sloshdock::dynamics {
namespace {

TEST(Orbit, MeanMotionFromAltitude) {
  const OrbitModel orbit = BuildOrbitModel(OrbitSpec(), "orbit");
  const double a = 6378137.0 + 600e3;
  EXPECT_DOUBLE_EQ(orbit.semi_major_axis, a);
  EXPECT_NEAR(orbit.mean_motion, std::sqrt(3.986004418e14 / (a * a * a)), 1e-18);
  // docs/physics.md 1 gives n ~ 1.0831e-3 rad/s and a period of ~96.7 min.
  EXPECT_NEAR(2.0 * M_PI / orbit.mean_motion / 60.0, 96.7, 0.05);
}

TEST(Orbit, StateTransitionMatrixSatisfiesTheCwEquations) {
  // d/dt Phi = A Phi with the CW system matrix, checked by central differences.
  const double n = 1.1e-3;
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  a.block<3, 3>(0, 3).setIdentity();
  a(3, 0) = 3.0 * n * n;
  a(3, 4) = 2.0 * n;
  a(4, 3) = -2.0 * n;
  a(5, 2) = -n * n;
  const double t = 1234.5;
  const double h = 1e-3;
  const Eigen::Matrix<double, 6, 6> derivative =
      (CwStateTransition(n, t + h) - CwStateTransition(n, t - h)) / (2.0 * h);
  EXPECT_LT((derivative - a * CwStateTransition(n, t)).norm(), 1e-9);
  EXPECT_LT((CwStateTransition(n, 0.0) - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-15);
}

// Free motion from 20 random initial states matches the closed-form CW solution to 1e-9 relative
// over one orbit, through the full tanker step.
TEST(Orbit, TankerFreeMotionMatchesClosedFormCwOverOneOrbit) {
  TankerSpec spec = testing::TestTankerSpec(0.5, OrbitModelKind::kClohessyWiltshire);
  spec.slosh.model = SloshModelKind::kRigid;  // no internal motion: the dry CoM is a CW particle
  spec.integrator.control_step = 10.0;
  spec.integrator.max_substep = 1.0;
  const TankerModel model = BuildTankerModel(spec);
  const double n = model.orbit.mean_motion;
  const int steps = static_cast<int>(std::ceil(2.0 * M_PI / n / spec.integrator.control_step));
  Rng rng(20);
  double worst = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    TankerState state;
    state.r_rsw = Eigen::Vector3d(rng.Uniform(-60, 60), rng.Uniform(-100, 100), rng.Uniform(-10, 10));
    state.v_rsw = Eigen::Vector3d(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05),
                                  rng.Uniform(-0.05, 0.05));
    Eigen::Matrix<double, 6, 1> s0;
    s0 << state.r_rsw, state.v_rsw;
    testing::RunConstantCommand(model, TankerWrench::Zero(), steps, &state, nullptr);
    const Eigen::Matrix<double, 6, 1> exact = CwStateTransition(n, state.time) * s0;
    const double position_error = (state.r_rsw - exact.head<3>()).norm() / exact.head<3>().norm();
    const double velocity_error = (state.v_rsw - exact.tail<3>()).norm() / exact.tail<3>().norm();
    worst = std::max({worst, position_error, velocity_error});
  }
  RecordProperty("worst_relative_error", FormatNumber(worst));
  EXPECT_LT(worst, 1e-9);
}

// The nonlinear relative model against an inertial two-body propagation of both spacecraft.
TEST(Orbit, TwoBodyRelativeModelMatchesInertialPropagation) {
  OrbitSpec spec;
  spec.model = OrbitModelKind::kTwoBody;
  const OrbitModel orbit = BuildOrbitModel(spec, "orbit");
  const double n = orbit.mean_motion;
  const double a = orbit.semi_major_axis;
  // Relative state in RSW, including a large separation where CW would be visibly wrong.
  const Eigen::Vector3d r0(500.0, -2000.0, 300.0);
  const Eigen::Vector3d v0(0.3, -0.2, 0.1);

  // Inertial frame aligned with RSW at t = 0: target at (a, 0, 0) moving along +y.
  using State6 = Eigen::Matrix<double, 6, 1>;
  auto two_body = [&](const State6& s, State6* ds) {
    const Eigen::Vector3d p = s.head<3>();
    ds->head<3>() = s.tail<3>();
    ds->tail<3>() = -orbit.mu * p / std::pow(p.norm(), 3);
  };
  State6 target;
  target << a, 0, 0, 0, n * a, 0;
  State6 chaser;
  const Eigen::Vector3d frame_rate(0, 0, n);
  chaser << target.head<3>() + r0, target.tail<3>() + v0 + frame_rate.cross(r0);

  State6 relative;
  relative << r0, v0;
  auto relative_model = [&](const State6& s, State6* ds) {
    ds->head<3>() = s.tail<3>();
    ds->tail<3>() = RelativeGravityAcceleration(orbit, s.head<3>(), s.tail<3>());
  };
  const double h = 0.5;
  const int steps = 6000;
  for (int k = 0; k < steps; ++k) {
    Rk4Step(&target, h, two_body);
    Rk4Step(&chaser, h, two_body);
    Rk4Step(&relative, h, relative_model);
  }
  // Express the inertial difference in the RSW frame at the final time.
  const double angle = n * h * steps;
  Eigen::Matrix3d rsw_to_inertial;
  rsw_to_inertial << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  const Eigen::Vector3d r_inertial = rsw_to_inertial.transpose() * (chaser.head<3>() - target.head<3>());
  EXPECT_LT((r_inertial - relative.head<3>()).norm() / relative.head<3>().norm(), 1e-8);
  // And CW differs from it at this separation (the model is really nonlinear).
  OrbitSpec cw_spec;
  const OrbitModel cw = BuildOrbitModel(cw_spec, "orbit");
  State6 linear;
  linear << r0, v0;
  const State6 cw_final = CwStateTransition(cw.mean_motion, h * steps) * linear;
  EXPECT_GT((cw_final.head<3>() - relative.head<3>()).norm(), 1.0);
}

TEST(Orbit, BadInputNamesTheField) {
  OrbitSpec spec;
  spec.altitude = -5.0;
  try {
    BuildOrbitModel(spec, "orbit");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("orbit.altitude"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseOrbitModelKind("orbit.model", "kepler"), InputError);
}

}  // namespace
}  // namespace sloshdock::dynamics
