// The slosh-load seam (slosh/slosh_load_provider.h) tested by co-simulation of the same model:
// an outside provider that integrates the project's own pendulum separately, driven by the
// hub's motion over each substep, against the built-in coupled pendulum. The co-simulated
// vehicle converges to the coupled one as the substep shrinks, at the first order of the
// explicit, staggered coupling; the order and the error at the default substep (0.1 s) are
// measured here (recorded as test properties and printed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "pendulum_co_simulation.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {
namespace {

// A vehicle at 50 % fill with an offset tank, the liquid swinging from a 20 deg start.
TankerSpec CoSimulationVehicle(double max_substep) {
  TankerSpec spec;
  spec.slosh.fill = 0.5;
  spec.body.tank_offset = Eigen::Vector3d(0.3, 0.0, -0.2);
  spec.integrator.max_substep = max_substep;
  return spec;
}

TankerState StartState() {
  TankerState s;
  s.q_rsw_body = Eigen::Quaterniond::Identity();
  const double tilt = 20.0 * M_PI / 180.0;
  s.pendulum_direction_body = Eigen::Vector3d(-std::cos(tilt), std::sin(tilt), 0.0);
  s.pendulum_rate_body = Eigen::Vector3d::Zero();
  return s;
}

// The command of control step k: thrust pulses along and across, and a torque.
TankerWrench CommandAt(int k) {
  TankerWrench w = TankerWrench::Zero();
  if (k < 30) w(0) = 12.0;
  else if (k < 50) w(1) = -8.0;
  if (k >= 10 && k < 25) w(5) = 1.5;
  return w;
}

struct Flight {
  std::vector<Eigen::Vector3d> position, rate;
  std::vector<double> slosh_force;
};

Flight FlyBuiltIn(double max_substep, int steps) {
  const TankerModel model = BuildTankerModel(CoSimulationVehicle(max_substep));
  TankerState s = StartState();
  TankerStepOutput out;
  Flight f;
  for (int k = 0; k < steps; ++k) {
    StepTanker(model, CommandAt(k), &s, &out);
    f.position.push_back(s.r_rsw);
    f.rate.push_back(s.w_body);
    f.slosh_force.push_back(out.slosh_mean.force_body.norm());
  }
  return f;
}

Flight FlyCoSimulated(double max_substep, int steps, int* calls = nullptr, int* substeps = nullptr) {
  const TankerModel model = BuildTankerModel(CoSimulationVehicle(max_substep));
  testing::PendulumCoSimulation pendulum(model);
  OutsideSloshStepper stepper(model, &pendulum);
  TankerState s = StartState();
  stepper.Start(s);
  TankerStepOutput out;
  Flight f;
  for (int k = 0; k < steps; ++k) {
    stepper.Step(CommandAt(k), &s, &out);
    if (substeps != nullptr) *substeps += out.substeps;
    f.position.push_back(s.r_rsw);
    f.rate.push_back(s.w_body);
    f.slosh_force.push_back(out.slosh_mean.force_body.norm());
  }
  if (calls != nullptr) *calls = pendulum.calls;
  return f;
}

// The largest position [m] and body-rate [rad/s] differences over the flight.
std::pair<double, double> MaxDifference(const Flight& a, const Flight& b) {
  double position = 0.0, rate = 0.0;
  for (std::size_t k = 0; k < a.position.size(); ++k) {
    position = std::max(position, (a.position[k] - b.position[k]).norm());
    rate = std::max(rate, (a.rate[k] - b.rate[k]).norm());
  }
  return {position, rate};
}

TEST(OutsideSlosh, ACoSimulatedPendulumConvergesToTheCoupledOneAtFirstOrder) {
  constexpr int kSteps = 120;  // 120 s
  const std::vector<double> substeps = {0.1, 0.05, 0.025, 0.0125};
  std::vector<double> position_error, rate_error;
  for (double h : substeps) {
    const auto [position, rate] = MaxDifference(FlyCoSimulated(h, kSteps), FlyBuiltIn(h, kSteps));
    position_error.push_back(position);
    rate_error.push_back(rate);
    std::printf("substep %.4f s: max position difference %.3e m, max body-rate difference %.3e rad/s\n", h,
                position, rate);
  }
  for (std::size_t i = 0; i + 1 < substeps.size(); ++i) {
    const double order = std::log2(position_error[i] / position_error[i + 1]);
    const double rate_order = std::log2(rate_error[i] / rate_error[i + 1]);
    std::printf("observed order %.3f -> %.4f s: position %.2f, body rate %.2f\n", substeps[i], substeps[i + 1],
                order, rate_order);
    RecordProperty("position_order_" + std::to_string(i), std::to_string(order));
    // Every halving of the substep shrinks the difference.
    EXPECT_LT(position_error[i + 1], position_error[i]) << "substep " << substeps[i];
    EXPECT_LT(rate_error[i + 1], rate_error[i]) << "substep " << substeps[i];
    // The explicit, staggered coupling is first order in the substep: measured 1.01 and 1.01 for
    // the position, 1.04 and 1.02 for the rate below 0.05 s (the first halving, from 0.1 s, is not
    // yet asymptotic for the position: 0.71).
    if (i >= 1) {
      EXPECT_NEAR(order, 1.0, 0.1) << "substep " << substeps[i];
      EXPECT_NEAR(rate_order, 1.0, 0.1) << "substep " << substeps[i];
    }
  }
  RecordProperty("position_error_at_default_substep_m", std::to_string(position_error[0]));
  RecordProperty("rate_error_at_default_substep_rad_s", std::to_string(rate_error[0]));
}

TEST(OutsideSlosh, ThePendulumMovesTheHubAndIsCalledOncePerSubstep) {
  int calls = 0, substeps = 0;
  const Flight cosimulated = FlyCoSimulated(0.1, 20, &calls, &substeps);
  // At least ten 0.1 s substeps per 1 s step (more where a thruster's window ends inside one).
  EXPECT_GE(substeps, 20 * 10);
  EXPECT_EQ(calls, substeps);
  // Without the liquid's swing (a rigid liquid) the hub flies otherwise.
  TankerSpec rigid = CoSimulationVehicle(0.1);
  rigid.slosh.model = SloshModelKind::kRigid;
  const TankerModel model = BuildTankerModel(rigid);
  TankerState s = StartState();
  TankerStepOutput out;
  for (int k = 0; k < 20; ++k) StepTanker(model, CommandAt(k), &s, &out);
  EXPECT_GT((s.w_body - cosimulated.rate.back()).norm(), 1e-4);
  EXPECT_GT(cosimulated.slosh_force.back(), 0.0);
}

}  // namespace
}  // namespace sloshdock::dynamics
