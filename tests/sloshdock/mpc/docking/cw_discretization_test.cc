// The prediction model's exact zero-order hold against the closed-form CW state transition
// matrix and against a fine numerical integration with constant thrust.
#include "sloshdock/mpc/docking/cw_discretization.h"

#include <gtest/gtest.h>

#include "sloshdock/dynamics/orbit/orbit.h"
#include "sloshdock/dynamics/rk4.h"

namespace sloshdock::mpc {
namespace {

TEST(CwDiscretization, StateMatrixIsTheCwStateTransitionMatrix) {
  const double n = 1.0831e-3;
  for (double dt : {0.5, 2.0, 10.0, 300.0}) {
    const CwDiscrete d = DiscretizeCw(n, 486.0, dt);
    const Matrix6 phi = dynamics::CwStateTransition(n, dt);
    EXPECT_LT((d.A - phi).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, phi.cwiseAbs().maxCoeff()))
        << "dt " << dt;
  }
}

TEST(CwDiscretization, InputMatrixMatchesConstantThrustIntegration) {
  const double n = 1.0831e-3, mass = 486.0, dt = 2.0;
  const CwDiscrete d = DiscretizeCw(n, mass, dt);
  const CwContinuous c = CwContinuousModel(n, mass);
  const Eigen::Vector3d force(3.0, -7.0, 1.5);
  Vector6 s0;
  s0 << 10.0, -50.0, 2.0, 0.01, 0.02, -0.03;
  // RK4 with 2000 steps of the continuous model under the constant force.
  Vector6 s = s0;
  for (int k = 0; k < 2000; ++k) {
    dynamics::Rk4Step(&s, dt / 2000, [&](const Vector6& x, Vector6* dx) { *dx = c.A * x + c.B * force; });
  }
  EXPECT_LT((d.A * s0 + d.B * force - s).cwiseAbs().maxCoeff(), 1e-12);
  // Small-n limit: the double integrator's [dt^2/2, dt] / m.
  const CwDiscrete free = DiscretizeCw(0.0, mass, dt);
  EXPECT_NEAR(free.B(0, 0), 0.5 * dt * dt / mass, 1e-16);
  EXPECT_NEAR(free.B(3, 0), dt / mass, 1e-16);
}

TEST(CwDiscretization, MatrixExponentialOfARotationGenerator) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2, 2);
  m(0, 1) = -3.0;
  m(1, 0) = 3.0;
  const Eigen::MatrixXd e = MatrixExponential(m);
  EXPECT_NEAR(e(0, 0), std::cos(3.0), 1e-14);
  EXPECT_NEAR(e(1, 0), std::sin(3.0), 1e-14);
}

}  // namespace
}  // namespace sloshdock::mpc
