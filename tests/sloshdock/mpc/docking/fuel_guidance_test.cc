// The fuel-optimal guidance (mpc.input_cost l1): the 1-norm transfer to the approach gate and the
// hand-over to the final approach, the planner's settings and their errors, and the absence of heap
// allocation in re-plans, the hand-over included.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "../../counting_malloc.h"
#include "mpc_test_support.h"
#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/docking/docking_monitor.h"
#include "sloshdock/mpc/docking/fuel_floor.h"

namespace sloshdock::mpc {
namespace {

using ::testing::HasSubstr;

dynamics::TankerState SeededStart(const dynamics::TankerModel& model,
                                  const dynamics::DockingScenarioSpec& scenario, std::uint64_t seed) {
  Rng rng(seed);
  return dynamics::SampleDockingInitialState(scenario, model.orbit.mean_motion, &rng);
}

TEST(FuelGuidance, TransferPlansAOneNormPathToTheGateOnCoarseStages) {
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  const dynamics::DockingScenarioSpec scenario;
  const MpcSpec spec;
  ASSERT_EQ(spec.input_cost, InputCost::kL1);  // the default
  MpcPlanner planner(spec, scenario, model.total_mass, model.orbit.mean_motion);
  Vector6 s0;
  s0 << 30.0, -90.0, -5.0, -0.02, 0.02, -0.03;
  ASSERT_EQ(planner.Plan(0.0, s0).status, QpStatus::kSolved);
  EXPECT_TRUE(planner.in_transfer());
  const MpcPlan& plan = planner.plan();
  EXPECT_EQ(plan.stage_dt, spec.transfer_stage_dt);
  ASSERT_EQ(static_cast<int>(plan.forces.size()), spec.transfer_horizon);
  // The arrival: distance to the gate / transfer_speed in whole stages.
  const Vector6 gate = MpcPlanner::GateState(spec, scenario);
  const double to_gate = (s0.head<3>() - gate.head<3>()).norm();
  const int arrival = static_cast<int>(std::ceil(to_gate / spec.transfer_speed / spec.transfer_stage_dt));
  ASSERT_LT(arrival, spec.transfer_horizon);
  EXPECT_LT((plan.states[arrival].head<3>() - gate.head<3>()).norm(), 0.05);
  EXPECT_LT((plan.states[arrival].tail<3>() - gate.tail<3>()).norm(), 1e-3);
  // Bang-coast-bang: most stages before the arrival fly no force, and the planned impulse
  // is within a few per cent of the transfer's own fuel floor (the same LP without the zone
  // and keep-out rows, at 1 s steps instead of 20 s).
  int coasting = 0;
  double impulse = 0.0;
  for (int k = 0; k < arrival; ++k) {
    coasting += plan.forces[k].lpNorm<1>() < 1e-3 ? 1 : 0;
    impulse += plan.forces[k].lpNorm<1>() * plan.stage_dt;
  }
  EXPECT_GE(coasting, arrival / 2) << "of " << arrival << " stages";
  FuelFloorProblem floor;
  floor.start = s0;
  floor.target = gate;
  floor.mass = model.total_mass;
  floor.mean_motion = model.orbit.mean_motion;
  floor.flight_time = arrival * spec.transfer_stage_dt;
  const FuelFloorResult least = ComputeFuelFloor(floor);
  ASSERT_EQ(least.status, QpStatus::kSolved);
  EXPECT_GE(impulse, least.impulse * (1.0 - 1e-6));
  EXPECT_LT(impulse, 1.05 * least.impulse);
  // Re-plans every transfer stage.
  EXPECT_FALSE(planner.ReplanDue(spec.transfer_replan_period - 1.0));
  EXPECT_TRUE(planner.ReplanDue(spec.transfer_replan_period));
}

TEST(FuelGuidance, HandsOverAtTheGateAndDocksPrecisely) {
  const dynamics::DockingScenarioSpec scenario;
  for (double fill : {0.1, 0.9}) {
    dynamics::TankerSpec tanker;
    tanker.slosh.fill = fill;
    const dynamics::TankerModel model = dynamics::BuildTankerModel(tanker);
    dynamics::TankerState state = SeededStart(model, scenario, 21);
    MpcDockingController controller(MpcSpec(), AttitudeTrackerSpec(), scenario, model);
    controller.Reset(state);
    dynamics::DockingMonitor monitor(scenario, model.orbit.mean_motion, 1.0, scenario.time_limit);
    monitor.Reset(state);
    dynamics::TankerStepOutput out;
    dynamics::DockingOutcome outcome = dynamics::DockingOutcome::kRunning;
    double handover = -1.0, handover_distance = 0.0;
    const Eigen::Vector3d docked = dynamics::DockedPosition(scenario);
    while (outcome == dynamics::DockingOutcome::kRunning) {
      const bool before = controller.planner().in_transfer() || state.time == 0.0;
      dynamics::StepTanker(model, controller.Act(state), &state, &out);
      if (before && !controller.planner().in_transfer() && handover < 0.0) {
        handover = state.time;
        handover_distance = (state.r_rsw - docked).norm();
      }
      outcome = monitor.Update(state, out);
    }
    EXPECT_EQ(outcome, dynamics::DockingOutcome::kDocked) << "fill " << fill;
    EXPECT_TRUE(monitor.metrics().docked_precisely) << "fill " << fill;
    EXPECT_GT(handover, 0.0);
    EXPECT_NEAR(handover_distance, MpcSpec().transfer_distance, 2.0) << "fill " << fill;
    EXPECT_EQ(controller.planner().stats().failures, 0);
  }
}

TEST(FuelGuidance, ReplansAndTheHandOverAllocateNothing) {
  // Probe: the interposed malloc must see allocations (another definition may have won).
  sloshdock::testing::g_mallocs = 0;
  sloshdock::testing::g_count_mallocs = true;
  void* volatile probe = std::malloc(64);
  sloshdock::testing::g_count_mallocs = false;
  std::free(probe);
  if (sloshdock::testing::g_mallocs.load() == 0) GTEST_SKIP() << "malloc is not interposed in this program";

  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  const dynamics::DockingScenarioSpec scenario;
  dynamics::TankerState state = SeededStart(model, scenario, 21);
  MpcDockingController controller(MpcSpec(), AttitudeTrackerSpec(), scenario, model);
  controller.Reset(state);
  dynamics::TankerStepOutput out;
  // The first plan sets everything up (both phases); every later step, re-plans and the
  // hand-over to the final approach included, allocates nothing.
  dynamics::StepTanker(model, controller.Act(state), &state, &out);
  const Eigen::Vector3d docked = dynamics::DockedPosition(scenario);
  long mallocs = 0;
  int steps = 0;
  bool handed_over = false;
  while ((state.r_rsw - docked).norm() > 5.0 && steps < 5000) {
    sloshdock::testing::g_mallocs = 0;
    sloshdock::testing::g_count_mallocs = true;
    const dynamics::TankerWrench wrench = controller.Act(state);
    sloshdock::testing::g_count_mallocs = false;
    mallocs += sloshdock::testing::g_mallocs.load();
    dynamics::StepTanker(model, wrench, &state, &out);
    handed_over = handed_over || !controller.planner().in_transfer();
    ++steps;
  }
  EXPECT_TRUE(handed_over);
  EXPECT_GT(controller.planner().stats().plans, 30);
  EXPECT_EQ(mallocs, 0) << "over " << steps << " steps";
}

TEST(FuelGuidance, InputCostSettingsAreCheckedAndNamed) {
  MpcSpec spec;
  ReadMpcSpec(ConfigNode::Parse("mpc:\n  input_cost: quadratic\n", "t"), &spec);
  EXPECT_EQ(spec.input_cost, InputCost::kQuadratic);
  for (const char* yaml : {"mpc:\n  input_cost: cubic\n", "mpc:\n  approach_input_cost: 2\n"}) {
    MpcSpec bad;
    try {
      ReadMpcSpec(ConfigNode::Parse(yaml, "bad.yaml"), &bad);
      ADD_FAILURE() << yaml << " was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_THAT(message, HasSubstr("input_cost"));
      EXPECT_THAT(message, HasSubstr("quadratic, l1"));
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  spec = MpcSpec();
  spec.l1_force_weight = 0.0;
  EXPECT_THAT([&] { ValidateMpcSpec(spec); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("mpc.l1_force_weight")));
  spec = MpcSpec();
  spec.transfer_replan_period = 7.0;
  EXPECT_THAT([&] { ValidateMpcSpec(spec); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("mpc.transfer_replan_period")));
  // The YAML writer and reader agree on every new key.
  spec = MpcSpec();
  spec.transfer_speed = 0.07;
  spec.approach_input_cost = InputCost::kL1;
  MpcSpec back;
  const ConfigNode root = ConfigNode::Parse(MpcSpecToYaml(spec, AttitudeTrackerSpec()), "t");
  ReadMpcSpec(root, &back);
  EXPECT_EQ(MpcSpecToYaml(back, AttitudeTrackerSpec()), MpcSpecToYaml(spec, AttitudeTrackerSpec()));
}

TEST(FuelGuidance, PinnedEarlierSettingsKeepThePaperPlanner) {
  // What a config written before the fuel guidance meant: no transfer, the 17 rows per stage
  // and the isotropic speed box of the quadratic planner.
  MpcSpec spec;
  PinPreFuelGuidanceDefaults(&spec);
  EXPECT_EQ(spec.input_cost, InputCost::kQuadratic);
  EXPECT_EQ(spec.speed_box_axial_share, 0.0);
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  MpcPlanner planner(spec, dynamics::DockingScenarioSpec(), model.total_mass, model.orbit.mean_motion);
  Vector6 s0;
  s0 << 30.0, -90.0, -5.0, 0.0, 0.0, 0.0;
  ASSERT_EQ(planner.Plan(0.0, s0).status, QpStatus::kSolved);
  EXPECT_FALSE(planner.in_transfer());
  EXPECT_EQ(planner.plan().stage_dt, spec.stage_dt);
  EXPECT_EQ(planner.last_qp().C[1].rows(), DockingQpBuilder::kRowsPerStage);
  EXPECT_EQ(planner.last_qp().C[0].rows(), 0);
}

}  // namespace
}  // namespace sloshdock::mpc

namespace sloshdock::mpc {
namespace {

TEST(FuelGuidance, ShippedConfigMirrorsTheInClassDefaults) {
  // configs/mpc_docking.yaml is the defaults written out (docs/design.md rule 8): its mpc, attitude
  // and scenario sections read back to the structs' own defaults.
  const ConfigNode root =
      ConfigNode::LoadFile(std::string(SLOSHDOCK_SOURCE_DIR) + "/configs/mpc_docking.yaml");
  MpcSpec mpc;
  AttitudeTrackerSpec attitude;
  dynamics::DockingScenarioSpec scenario;
  ReadMpcSpec(root, &mpc);
  ReadAttitudeTrackerSpec(root, &attitude);
  dynamics::ReadDockingScenarioSpec(root, &scenario);
  EXPECT_EQ(MpcSpecToYaml(mpc, attitude), MpcSpecToYaml(MpcSpec(), AttitudeTrackerSpec()));
  EXPECT_EQ(dynamics::DockingScenarioSpecToYaml(scenario),
            dynamics::DockingScenarioSpecToYaml(dynamics::DockingScenarioSpec()));
}

}  // namespace
}  // namespace sloshdock::mpc
