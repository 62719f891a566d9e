// The planner's reference trajectory s_hat(t), s_hat'(t) (used by the RL-MPC reward, paper
// eq. 16): it passes through the planned states at the stage times, is continuous across stage
// boundaries, and its derivative is both the finite difference of s_hat inside every stage and
// the Clohessy-Wiltshire right-hand side with the planned force.
#include <gtest/gtest.h>

#include <cmath>

#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/mpc/docking/mpc_planner.h"

namespace sloshdock::mpc {
namespace {

class PlannerReference : public ::testing::Test {
 protected:
  void SetUp() override {
    s0_ << 20.0, -60.0, 3.0, 0.01, 0.02, -0.005;
    ASSERT_EQ(planner_.Plan(kStart, s0_).status, QpStatus::kSolved);
    ASSERT_TRUE(planner_.plan().valid);
  }

  static constexpr double kStart = 250.0;  // plan time [s]
  const dynamics::TankerModel model_ = dynamics::BuildTankerModel(dynamics::TankerSpec());
  MpcPlanner planner_{MpcSpec(), dynamics::DockingScenarioSpec(), model_.total_mass,
                      model_.orbit.mean_motion};
  Vector6 s0_;
};

TEST_F(PlannerReference, PassesThroughThePlannedStatesAtTheStageTimes) {
  const MpcPlan& plan = planner_.plan();
  const int N = static_cast<int>(plan.forces.size());
  ASSERT_EQ(static_cast<int>(plan.states.size()), N + 1);
  EXPECT_EQ(plan.start_time, kStart);
  EXPECT_LT((plan.states[0] - s0_).norm(), 1e-9);
  Vector6 s_hat, s_dot;
  for (int k = 0; k <= N; ++k) {
    planner_.Reference(kStart + k * plan.stage_dt, &s_hat, &s_dot);
    // The last state is reached by propagating through the last stage, hence the looser bound
    // (the QP's dynamics rows hold to its tolerance, not bit for bit).
    EXPECT_LT((s_hat - plan.states[k]).norm(), k < N ? 1e-9 : 1e-6) << "stage " << k;
  }
  // Continuity: just before each stage time the propagation of the previous stage arrives at
  // that stage's state.
  for (int k = 1; k < N; k += 7) {
    planner_.Reference(kStart + k * plan.stage_dt - 1e-7, &s_hat, &s_dot);
    EXPECT_LT((s_hat - plan.states[k]).norm(), 1e-6) << "stage " << k;
  }
}

TEST_F(PlannerReference, DerivativeIsTheFiniteDifferenceInsideEveryStage) {
  const MpcPlan& plan = planner_.plan();
  const int N = static_cast<int>(plan.forces.size());
  const double h = 1e-3;  // well inside a 2 s stage for every sampled fraction
  for (int k : {0, 1, 2, 9, N / 2, N - 2, N - 1}) {
    for (double fraction : {0.1, 0.37, 0.5, 0.83}) {
      const double t = kStart + (k + fraction) * plan.stage_dt;
      Vector6 s_hat, s_dot, before, after, unused;
      planner_.Reference(t, &s_hat, &s_dot);
      planner_.Reference(t - h, &before, &unused);
      planner_.Reference(t + h, &after, &unused);
      const Vector6 numeric = (after - before) / (2.0 * h);
      EXPECT_LT((s_dot - numeric).norm(), 1e-9 * (1.0 + s_dot.norm()))
          << "stage " << k << " fraction " << fraction << ": " << (s_dot - numeric).transpose();
    }
  }
}

TEST_F(PlannerReference, DerivativeIsTheCwRightHandSideWithThePlannedForce) {
  // docs/physics.md section 2: x'' = 3n^2 x + 2n y' + F_x/M, y'' = -2n x' + F_y/M, z'' = -n^2 z + F_z/M.
  const MpcPlan& plan = planner_.plan();
  const double n = model_.orbit.mean_motion;
  const double mass = model_.total_mass;
  for (double t : {kStart + 0.3, kStart + 5.1, kStart + 41.7, kStart + 77.9}) {
    Vector6 s, s_dot;
    planner_.Reference(t, &s, &s_dot);
    const Eigen::Vector3d f = planner_.Force(t);
    Vector6 expected;
    expected << s(3), s(4), s(5), 3.0 * n * n * s(0) + 2.0 * n * s(4) + f.x() / mass,
        -2.0 * n * s(3) + f.y() / mass, -n * n * s(2) + f.z() / mass;
    EXPECT_LT((s_dot - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "t " << t;
  }
  // The planned force is not trivially zero, or the check above would not test the input path.
  double largest = 0.0;
  for (const Eigen::Vector3d& u : plan.forces) largest = std::max(largest, u.norm());
  EXPECT_GT(largest, 1e-3);
}

}  // namespace
}  // namespace sloshdock::mpc
