// The docking QP: our Riccati interior-point solver against Ipopt on 200 docking QPs per horizon
// with every constraint type active somewhere, the convexified rows, warm starts along a
// closed-loop run, exact slack penalties.
#include "sloshdock/mpc/docking/docking_qp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/mpc/docking/docking_qp_samples.h"
#include "sloshdock/mpc/qp/ipopt_qp_solver.h"
#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

namespace sloshdock::mpc {
namespace {

// Row groups of DockingQpBuilder.
const char* RowGroup(int row) {
  if (row < 3) return "zone";
  if (row < 6) return "max_speed";
  if (row < 10) return "corridor";
  if (row == 10) return "keep_out";
  if (row < DockingQpBuilder::kRowsPerStage) return "speed_limit";
  return "input_l1";
}

// The quadratic planner of paper eq. 5 (the settings before the fuel guidance).
MpcSpec QuadraticSpec() {
  MpcSpec spec;
  PinPreFuelGuidanceDefaults(&spec);
  return spec;
}

// The 1-norm input cost on the docking QP itself (no transfer phase: every sample is this QP).
MpcSpec L1Spec() {
  MpcSpec spec;
  spec.input_cost = InputCost::kL1;
  spec.transfer_distance = 0.0;
  return spec;
}

void CompareWithIpopt(int horizon, const MpcSpec& base, bool every_group_active = true) {
  const std::vector<DockingQpSample> samples = MakeDockingQpSamples(200, horizon, 2.0, 77, base);
  std::map<std::string, int> active;
  double worst_objective = 0.0, worst_violation = 0.0;
  int ipopt_failures = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const DockingQp& qp = samples[i].qp;
    // Both solvers a decade tighter than the planner's 1e-9: on the contact-targeting QPs the
    // objective error at 1e-9 reaches 1.1e-6 relative for our solver and 2.3e-6 for Ipopt at 1e-10
    // (sample 3, horizon 100: optimum 9.8109051, measured with tolerance 1e-12), which this 1e-6
    // comparison cannot resolve. The 1-norm rows make the QP nearly a linear programme, whose
    // degenerate optimum the interior point approaches more slowly: those QPs are solved with the
    // planner's own settings (tolerance 1e-9, 100 iterations).
    RiccatiIpmSolver<6, 3> own;
    IpmSettings own_settings;
    own_settings.tolerance = base.input_cost == InputCost::kL1 ? base.solver_tolerance : 1e-10;
    own_settings.max_iterations = base.max_iterations;
    ASSERT_EQ(own.Setup(qp, own_settings).status, QpStatus::kSolved);
    const QpResult mine = own.Solve();
    ASSERT_EQ(mine.status, QpStatus::kSolved) << "sample " << i << " (" << samples[i].region << ")";
    IpoptOcpQpSolver<6, 3> ipopt;
    IpoptQpSettings settings;
    settings.tolerance = 1e-12;
    ipopt.Setup(qp, settings);
    const QpResult oracle = ipopt.Solve();
    if (oracle.status != QpStatus::kSolved) {
      ++ipopt_failures;
      continue;
    }
    const double relative = std::fabs(mine.objective - oracle.objective) /
                            std::max(1.0, std::fabs(oracle.objective));
    worst_objective = std::max(worst_objective, relative);
    EXPECT_LT(relative, 1e-6) << "sample " << i << " (" << samples[i].region << ")";

    // Every constraint to 1e-7: hard ones directly, soft rows up to the slack they report.
    const OcpQpSolution<6, 3>& s = own.solution();
    double hard = 0.0, soft_rows = 0.0;
    OcpQpViolation(qp, s, &hard, &soft_rows);
    double soft_beyond_slack = 0.0;
    for (int k = 0; k <= qp.horizon; ++k) {
      Eigen::VectorXd row = qp.C[k] * s.x[k];
      if (k < qp.horizon) row += qp.D[k] * s.u[k];
      for (Eigen::Index r = 0; r < row.size(); ++r) {
        soft_beyond_slack = std::max({soft_beyond_slack, qp.lower[k](r) - s.slack_lower[k](r) - row(r),
                                      row(r) - qp.upper[k](r) - s.slack_upper[k](r)});
        const bool at_lower = std::isfinite(qp.lower[k](r)) && row(r) - qp.lower[k](r) < 1e-6;
        const bool at_upper = std::isfinite(qp.upper[k](r)) && qp.upper[k](r) - row(r) < 1e-6;
        if (at_lower || at_upper) ++active[RowGroup(static_cast<int>(r))];
      }
      if (k < qp.horizon) {
        for (int j = 0; j < 3; ++j) {
          if (qp.u_upper[k](j) - std::fabs(s.u[k](j)) < 1e-6) ++active["input_box"];
        }
      }
    }
    worst_violation = std::max({worst_violation, hard, soft_beyond_slack});
    EXPECT_LT(hard, 1e-7) << "sample " << i;
    EXPECT_LT(soft_beyond_slack, 1e-7) << "sample " << i;
  }
  EXPECT_EQ(ipopt_failures, 0);
  if (every_group_active) {
    for (const char* group : {"zone", "max_speed", "corridor", "keep_out", "speed_limit", "input_box"}) {
      EXPECT_GT(active[group], 0) << group << " never active";
    }
  }
  if (base.input_cost == InputCost::kL1 && base.transfer_distance == 0.0) {
    EXPECT_GT(active["input_l1"], 0) << "no planned force is zero";
  }
  ::testing::Test::RecordProperty("worst_relative_objective_gap", FormatNumber(worst_objective));
  ::testing::Test::RecordProperty("worst_constraint_violation", FormatNumber(worst_violation));
}

TEST(DockingQp, OwnSolverMatchesIpoptOn200ProblemsHorizon50) { CompareWithIpopt(50, QuadraticSpec()); }
TEST(DockingQp, OwnSolverMatchesIpoptOn200ProblemsHorizon100) { CompareWithIpopt(100, QuadraticSpec()); }
// The fuel (1-norm) input cost: the same 200 states, every constraint type still active.
TEST(DockingQp, L1InputCostMatchesIpoptOn200ProblemsHorizon50) { CompareWithIpopt(50, L1Spec()); }
// The default guidance's first plans: the 1-norm transfer QP (60 stages of 20 s) for the
// states beyond the gate, the final approach's QP for the others.
TEST(DockingQp, DefaultGuidanceQpsMatchIpoptOn200Problems) { CompareWithIpopt(50, MpcSpec(), false); }

TEST(DockingQp, L1InputCostPricesThePlannedImpulse) {
  // The objective's input part is l1_force_weight * stage_dt * sum |u| plus the small quadratic
  // term: recompute it from the solution and compare with the solver's slack penalties.
  const MpcSpec spec = L1Spec();
  const std::vector<DockingQpSample> samples = MakeDockingQpSamples(6, 50, 2.0, 3, spec);
  IpmSettings settings;
  settings.tolerance = spec.solver_tolerance;
  settings.max_iterations = spec.max_iterations;
  for (const DockingQpSample& sample : samples) {
    RiccatiIpmSolver<6, 3> solver;
    ASSERT_EQ(solver.Setup(sample.qp, settings).status, QpStatus::kSolved);
    ASSERT_EQ(solver.Solve().status, QpStatus::kSolved);
    const DockingQpSolution& s = solver.solution();
    for (int k = 0; k < sample.qp.horizon; ++k) {
      const int first = DockingQpBuilder::kRowsPerStage;
      for (int i = 0; i < 3; ++i) {
        // The two slacks of an input row are its force's positive and negative parts.
        EXPECT_NEAR(s.slack_upper[k](first + i) - s.slack_lower[k](first + i), s.u[k](i), 1e-6);
        EXPECT_NEAR(s.slack_upper[k](first + i) + s.slack_lower[k](first + i), std::fabs(s.u[k](i)), 1e-6);
      }
    }
  }
}

TEST(DockingQp, WarmStartsAlongAClosedLoopTakeAThirdOfColdIterations) {
  const std::vector<DockingQp> sequence = MakeClosedLoopDockingQps(120, 50, 5, QuadraticSpec());
  ASSERT_GE(sequence.size(), 100u);
  RiccatiIpmSolver<6, 3> warm;
  ASSERT_EQ(warm.Setup(sequence[0], IpmSettings()).status, QpStatus::kSolved);
  ASSERT_EQ(warm.Solve().status, QpStatus::kSolved);
  long warm_iterations = 0, cold_iterations = 0;
  OcpQpSolution<6, 3> shifted;
  for (std::size_t i = 1; i < sequence.size(); ++i) {
    ShiftSolution(warm.solution(), &shifted);
    warm.UpdateProblem(sequence[i]);
    warm.WarmStart(shifted);
    const QpResult w = warm.Solve();
    ASSERT_EQ(w.status, QpStatus::kSolved) << "re-solve " << i;
    RiccatiIpmSolver<6, 3> cold;
    cold.Setup(sequence[i], IpmSettings());
    const QpResult c = cold.Solve();
    ASSERT_EQ(c.status, QpStatus::kSolved);
    EXPECT_NEAR(w.objective, c.objective, 1e-7 * std::max(1.0, std::fabs(c.objective)));
    warm_iterations += w.iterations;
    cold_iterations += c.iterations;
  }
  const double ratio = static_cast<double>(warm_iterations) / cold_iterations;
  ::testing::Test::RecordProperty("warm_over_cold_iterations", FormatNumber(ratio));
  EXPECT_LE(ratio, 1.0 / 3.0) << warm_iterations << " warm vs " << cold_iterations << " cold";
}

TEST(DockingQp, ExactPenaltyUsesNoSlackWhenFeasible) {
  // From rest in the start box every state row can hold: no slack at all.
  const std::vector<DockingQpSample> samples = MakeDockingQpSamples(6, 50, 2.0, 3, QuadraticSpec());
  const DockingQp& qp = samples[0].qp;  // "start_box"
  RiccatiIpmSolver<6, 3> solver;
  solver.Setup(qp, IpmSettings());
  const QpResult result = solver.Solve();
  ASSERT_EQ(result.status, QpStatus::kSolved);
  EXPECT_LT(result.max_slack, 1e-9);
  // The same problem with all rows hard has the same optimum.
  DockingQp hard = qp;
  for (int k = 0; k <= hard.horizon; ++k) {
    hard.soft_l1[k].setZero();
    hard.soft_l2[k].setZero();
  }
  RiccatiIpmSolver<6, 3> hard_solver;
  hard_solver.Setup(hard, IpmSettings());
  const QpResult hard_result = hard_solver.Solve();
  ASSERT_EQ(hard_result.status, QpStatus::kSolved);
  EXPECT_NEAR(result.objective, hard_result.objective, 1e-7 * std::fabs(hard_result.objective));
}

TEST(DockingQp, DisturbedStateIsStillFeasibleThroughSlack) {
  // Inside the keep-out sphere and outside the corridor: the hard problem has no solution,
  // the soft one reports the violation as slack.
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  const MpcSpec spec = QuadraticSpec();
  const dynamics::DockingScenarioSpec scenario;
  DockingQpBuilder builder(spec, scenario, model.total_mass, model.orbit.mean_motion);
  Vector6 s0;
  s0 << 6.0, -2.0, 0.0, 0.0, 0.0, 0.0;
  const std::vector<Eigen::Vector3d> positions(spec.horizon + 1, s0.head<3>());
  DockingQp qp;
  builder.Build(s0, positions, 0.0, &qp);
  RiccatiIpmSolver<6, 3> solver;
  solver.Setup(qp, IpmSettings());
  const QpResult result = solver.Solve();
  ASSERT_EQ(result.status, QpStatus::kSolved);
  EXPECT_GT(result.max_slack, 1.0);
}

TEST(DockingQp, RowsFollowTheLinearisationPoint) {
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  MpcSpec spec = QuadraticSpec();
  spec.horizon = 3;
  const dynamics::DockingScenarioSpec scenario;
  DockingQpBuilder builder(spec, scenario, model.total_mass, model.orbit.mean_motion);
  Vector6 s0 = Vector6::Zero();
  s0.head<3>() << 0.0, -30.0, 0.0;
  // Stage 1 far away (tangent row only), stage 2 in the corridor near the sphere, stage 3
  // beside the sphere outside the corridor.
  const std::vector<Eigen::Vector3d> positions = {
      s0.head<3>(), Eigen::Vector3d(0, -30, 0), Eigen::Vector3d(0.5, -8, 0), Eigen::Vector3d(9, -3, 0)};
  DockingQp qp;
  builder.Build(s0, positions, 0.0, &qp);
  EXPECT_EQ(qp.C[0].rows(), 0);
  // Stage 1: tangent half-space n = -S, bound R + margin; no corridor, no speed limit.
  EXPECT_NEAR(qp.C[1](10, 1), -1.0, 1e-15);
  EXPECT_DOUBLE_EQ(qp.lower[1](10), scenario.keep_out_radius + spec.constraint_margin);
  EXPECT_TRUE(std::isinf(qp.upper[1](6)));
  EXPECT_TRUE(std::isinf(qp.upper[1](11)));
  // Stage 2: corridor rows and speed limit active, tangent row off.
  EXPECT_TRUE(std::isfinite(qp.upper[2](6)));
  EXPECT_TRUE(std::isinf(qp.lower[2](10)));
  EXPECT_TRUE(std::isfinite(qp.upper[2](11)));
  // The docked position satisfies stage 2's corridor rows, a point off-axis does not.
  Vector6 docked = builder.target_state();
  const Eigen::VectorXd at_dock = qp.C[2] * docked;
  for (int r = 6; r < 10; ++r) EXPECT_LE(at_dock(r), qp.upper[2](r));
  Vector6 off_axis = docked;
  off_axis(0) += 1.0;
  EXPECT_GT((qp.C[2] * off_axis)(6), qp.upper[2](6));
  // Stage 3: tangent half-space along (9, -3, 0) / |.|.
  EXPECT_NEAR(qp.C[3](10, 0), 9.0 / std::sqrt(90.0), 1e-15);
  EXPECT_TRUE(std::isinf(qp.upper[3](6)));
  // Speed-limit rows: |v_i| <= (1 - margin)(v0 + c d) / sqrt(3) at the linearisation point.
  Vector6 probe = Vector6::Zero();
  probe.head<3>() = positions[2];
  const double distance = (positions[2] - scenario.target_port).norm();
  probe(3) = (1.0 - spec.speed_margin) *
             (scenario.speed_limit_base + scenario.speed_limit_slope * distance) / std::sqrt(3.0);
  EXPECT_NEAR((qp.C[2] * probe)(11), qp.upper[2](11), 1e-12);
}

}  // namespace
}  // namespace sloshdock::mpc
