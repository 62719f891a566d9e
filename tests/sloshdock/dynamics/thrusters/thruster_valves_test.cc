// The truth's latch valves: all open they change nothing, bit for bit; a shut valve's thruster
// fires nothing from the valve delay after its command on, a stuck-on one included.
#include "sloshdock/dynamics/thrusters/thruster_valves.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"

namespace sloshdock::dynamics {
namespace {

TankerModel Model() {
  TankerSpec spec;
  spec.slosh.fill = 0.5;
  return BuildTankerModel(spec);
}

// Thruster 0 fires +x: a +x force with no torque asks for thrusters 0 and 1 together.
TankerWrench PlusX() {
  TankerWrench w = TankerWrench::Zero();
  w(0) = 15.0;
  return w;
}

TEST(ThrusterValves, AllOpenTheStepIsBitIdentical) {
  const TankerModel model = Model();
  const ThrusterValves open;
  TankerState a, b;
  a.r_rsw = b.r_rsw = Eigen::Vector3d(0.0, -40.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    TankerWrench w = PlusX();
    w(4) = 0.3 * (k % 3 - 1);
    TankerStepOutput out_a, out_b;
    StepTanker(model, w, &a, &out_a);
    StepTanker(model, ThrusterReconfiguration{&open, 0}, w, &b, &out_b);
    ASSERT_EQ(PackTankerState(a), PackTankerState(b)) << "step " << k;
    ASSERT_EQ(out_a.pwm.on_time, out_b.pwm.on_time);
    ASSERT_EQ(out_a.pwm.impulse, out_b.pwm.impulse);
  }
}

TEST(ThrusterValves, AShutValveFiresNothingFromTheDelayAfterItsCommand) {
  const TankerModel model = Model();
  const double dt = model.spec.integrator.control_step;
  ThrusterValves valves;
  valves.Close(0, 10.2);
  EXPECT_DOUBLE_EQ(valves.closed_from(0), 10.2 + ThrusterValves::kCloseDelay);
  valves.Close(0, 30.0);  // a later command keeps the earlier closing
  EXPECT_DOUBLE_EQ(valves.closed_from(0), 10.7);
  TankerState state;
  for (int k = 0; k < 12; ++k) {
    const double start = state.time;
    TankerStepOutput out;
    StepTanker(model, ThrusterReconfiguration{&valves, 0}, PlusX(), &state, &out);
    const double allowed = std::clamp(10.7 - start, 0.0, dt);
    EXPECT_LE(out.pwm.on_time(0), allowed + 1e-12) << "step from " << start;
    if (start >= 10.7) {
      EXPECT_EQ(out.pwm.on_time(0), 0.0);
    }
    // The others fire as commanded, and the realised wrench is what the on-times give.
    EXPECT_GT(out.pwm.on_time(1), 0.0);
    EXPECT_TRUE(out.pwm.realised.isApprox(model.thrusters.influence * out.pwm.on_time / dt, 1e-12));
  }
}

TEST(ThrusterReconfiguration, AnExcludedThrusterIsNeverAllocatedAndTheRestIsReported) {
  // Thruster 0 isolated: the allocation aims at the closest wrench the other 11 give, and the
  // step reports what it allocated beside what fired.
  const TankerModel model = Model();
  TankerState state;
  TankerStepOutput out;
  StepTanker(model, ThrusterReconfiguration{nullptr, 1U << 0}, PlusX(), &state, &out);
  EXPECT_EQ(out.allocated_on_time(0), 0.0);
  EXPECT_EQ(out.allocated_on_time, out.pwm.on_time);
  EXPECT_TRUE(out.pwm.saturated);
  EXPECT_TRUE((out.pwm.realised + out.pwm.unachieved).isApprox(PlusX(), 1e-12));
  EXPECT_GT(out.pwm.unachieved(0), 0.0);
}

TEST(ThrusterValves, ShuttingAStuckOnThrusterMakesItFailedOff) {
  const TankerModel nominal = Model();
  FaultsSpec faults;
  faults.thrusters.stuck_on.push_back({4, 0.0, 1e6});
  const TankerModel truth = BuildTruthTankerModel(nominal.spec, faults);
  ThrusterValves valves;
  valves.Close(4, 3.0);
  TankerState state;
  for (int k = 0; k < 6; ++k) {
    const double start = state.time;
    TankerStepOutput out;
    StepTanker(truth, ThrusterReconfiguration{&valves, 0}, TankerWrench::Zero(), &state, &out);
    if (start + 1.0 <= 3.5) {
      EXPECT_EQ(out.pwm.on_time(4), 1.0) << "step from " << start;
    }
    if (start >= 3.5) {
      EXPECT_EQ(out.pwm.on_time(4), 0.0) << "step from " << start;
    }
    if (start == 3.0) {
      EXPECT_DOUBLE_EQ(out.pwm.on_time(4), 0.5);
    }
  }
}

TEST(ThrusterValves, SaveAndLoadKeepTheClosings) {
  ThrusterValves valves;
  valves.Close(7, 12.0);
  ThrusterValves loaded;
  loaded.LoadState(valves.SaveState());
  EXPECT_EQ(loaded.SaveState(), valves.SaveState());
  EXPECT_TRUE(loaded.any_closed());
  EXPECT_DOUBLE_EQ(loaded.closed_from(7), 12.5);
  std::string corrupt = valves.SaveState();
  corrupt.pop_back();
  EXPECT_THROW(loaded.LoadState(corrupt), InputError);
  EXPECT_EQ(loaded.SaveState(), valves.SaveState());
}

}  // namespace
}  // namespace sloshdock::dynamics
