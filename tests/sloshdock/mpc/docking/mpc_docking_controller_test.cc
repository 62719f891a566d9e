// The MPC-only baseline in closed loop (fast CI version): it docks on the coupled slosh simulator
// at every fill level without violating a constraint; and the planner's reference trajectory is
// consistent with its plan.
#include "sloshdock/mpc/docking/mpc_docking_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "mpc_test_support.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::mpc {
namespace {

TEST(MpcDockingController, DocksAtEveryFillWithoutViolatingConstraints) {
  const dynamics::DockingScenarioSpec scenario;
  for (double fill : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    dynamics::TankerSpec spec;
    spec.slosh.fill = fill;
    const dynamics::TankerModel model = dynamics::BuildTankerModel(spec);
    for (std::uint64_t seed : {11u, 12u}) {
      const testing::SeededEpisode episode = testing::RunSeededMpcEpisode(model, scenario, seed);
      const tasks::DockingEpisodeResult& r = episode.result;
      EXPECT_TRUE(r.success) << "fill " << fill << " seed " << seed << ": "
                             << ToString(r.metrics.outcome) << ", peak violation "
                             << r.metrics.peak_violation.Max() << ", lateral misalignment "
                             << r.metrics.final_errors.lateral_misalignment << ", closing speed "
                             << r.metrics.final_errors.closing_speed;
      EXPECT_EQ(episode.planner.failures, 0);
      EXPECT_LT(episode.planner.max_slack, 1e-6);
    }
  }
}

TEST(MpcPlanner, ReferenceTrajectoryIsThePlanAndItsDerivative) {
  // The quadratic planner's 2 s stages, and the default guidance's transfer (20 s stages).
  for (const InputCost cost : {InputCost::kQuadratic, InputCost::kL1}) {
  MpcSpec spec;
  spec.input_cost = cost;
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  MpcPlanner planner(spec, dynamics::DockingScenarioSpec(), model.total_mass, model.orbit.mean_motion);
  Vector6 s0;
  s0 << 20.0, -60.0, 3.0, 0.01, 0.02, 0.0;
  ASSERT_EQ(planner.Plan(100.0, s0).status, QpStatus::kSolved);
  const MpcPlan& plan = planner.plan();
  Vector6 s_hat, s_dot;
  for (int k = 0; k < 5; ++k) {
    planner.Reference(100.0 + k * plan.stage_dt, &s_hat, &s_dot);
    EXPECT_LT((s_hat - plan.states[k]).norm(), 1e-9);
    EXPECT_EQ(planner.Force(100.0 + k * plan.stage_dt + 0.5), plan.forces[k]);
  }
  // Inside a stage: the derivative is the finite difference of the reference.
  const double t = 100.0 + 1.65 * plan.stage_dt, h = 1e-4;
  Vector6 before, after, unused;
  planner.Reference(t - h, &before, &unused);
  planner.Reference(t + h, &after, &unused);
  planner.Reference(t, &s_hat, &s_dot);
  EXPECT_LT((s_dot - (after - before) / (2 * h)).norm(), 1e-8);
  const double period = cost == InputCost::kL1 ? spec.transfer_replan_period : spec.replan_period;
  EXPECT_FALSE(planner.ReplanDue(100.0 + period - 1.0));
  EXPECT_TRUE(planner.ReplanDue(100.0 + period));
  }
}

TEST(MpcPlanner, NanStateGivesAStatusNotACrash) {
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  MpcPlanner planner(MpcSpec(), dynamics::DockingScenarioSpec(), model.total_mass, model.orbit.mean_motion);
  Vector6 s0 = Vector6::Zero();
  s0(1) = std::nan("");
  const QpResult& r = planner.Plan(0.0, s0);
  EXPECT_EQ(r.status, QpStatus::kInvalidInput);
  EXPECT_FALSE(planner.plan().valid);
  EXPECT_EQ(planner.Force(0.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(planner.stats().failures, 1);
}

TEST(AttitudeTracker, LqrPolesHaveTheRequestedFrequencyAndDamping) {
  const double dt = 1.0, w = 0.3, zeta = 0.9;
  const Eigen::Vector2d k =
      DoubleIntegratorLqrGain(dt, std::pow(w, 4), (4 * zeta * zeta - 2) * w * w);
  Eigen::Matrix2d closed;
  closed << 1.0 - 0.5 * dt * dt * k(0), dt - 0.5 * dt * dt * k(1), -dt * k(0), 1.0 - dt * k(1);
  const Eigen::Vector2cd poles = closed.eigenvalues();
  // Map a discrete pole back to continuous time: s = log(z) / dt.
  const std::complex<double> s = std::log(poles(0)) / dt;
  const double natural = std::abs(s);
  EXPECT_NEAR(natural / w, 1.0, 0.15);
  EXPECT_NEAR(-s.real() / natural / zeta, 1.0, 0.15);
  EXPECT_LT(std::abs(poles(0)), 1.0);
  EXPECT_LT(std::abs(poles(1)), 1.0);
}

TEST(AttitudeTracker, BringsARigidTankerToTheReferenceAttitude) {
  dynamics::TankerSpec spec;
  spec.slosh.model = dynamics::SloshModelKind::kRigid;
  const dynamics::TankerModel model = dynamics::BuildTankerModel(spec);
  const AttitudeTracker tracker(AttitudeTrackerSpec(), model);
  dynamics::TankerState s;
  s.q_rsw_body = dynamics::DockingAttitude() * Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  dynamics::TankerStepOutput out;
  for (int k = 0; k < 200; ++k) {
    dynamics::TankerWrench wrench;
    wrench << Eigen::Vector3d::Zero(), tracker.Torque(s, dynamics::DockingAttitude(), Eigen::Vector3d::Zero());
    dynamics::StepTanker(model, wrench, &s, &out);
  }
  EXPECT_LT(math::AttitudeErrorAngle(dynamics::DockingAttitude(), s.q_rsw_body), 0.5 * M_PI / 180.0);
}

}  // namespace
}  // namespace sloshdock::mpc
