// The docking episode: the truth flies the command, the controller sees the measured state, a
// non-finite command ends the episode, the thrusters' impulse adds up as control effort, the
// faults reach the truth only, and a saved episode goes on bit-identically.
#include "sloshdock/tasks/docking_episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../dynamics/tanker/pendulum_co_simulation.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"

namespace sloshdock::tasks {
namespace {

// A controller that commands a fixed wrench and records what it was shown.
class ConstantController : public DockingEpisodeController {
 public:
  explicit ConstantController(const dynamics::TankerWrench& w) : wrench_(w) {}
  void Begin(const DockingEpisode&) override { ++begins; }
  dynamics::TankerWrench Command(const DockingEpisode& episode) override {
    last_seen = episode.measured();
    last_truth = episode.state();
    ++commands;
    return wrench_;
  }
  int begins = 0;
  int commands = 0;
  dynamics::TankerState last_seen;
  dynamics::TankerState last_truth;

 private:
  dynamics::TankerWrench wrench_;
};

dynamics::TankerState FarStart() {
  dynamics::TankerState start;
  start.r_rsw = Eigen::Vector3d(0, -50, 0);
  start.q_rsw_body = Eigen::Quaterniond::Identity();  // body x along R
  return start;
}

TEST(DockingEpisode, ThrustAddsUpAsEffortAndANanCommandEndsTheEpisode) {
  dynamics::DockingScenarioSpec scenario;
  scenario.time_limit = 50;
  dynamics::TankerWrench push = dynamics::TankerWrench::Zero();
  push(0) = 20.0;  // straight ahead along body x
  ConstantController pusher(push);
  DockingEpisode episode(dynamics::TankerSpec(), scenario, dynamics::FaultsSpec(), fdir::ThrusterFdirSpec());
  episode.Reset(FarStart(), 1);
  FlyDockingEpisode(&episode, &pusher, nullptr);
  EXPECT_EQ(episode.outcome(), dynamics::DockingOutcome::kTimeLimit);
  EXPECT_EQ(pusher.begins, 1);
  EXPECT_EQ(pusher.commands, 50);
  EXPECT_EQ(episode.metrics().steps, 50);
  // Two +x thrusters full on for 50 s.
  EXPECT_NEAR(episode.metrics().control_effort, 2 * 10.0 * 50.0, 1e-9);
  // No fuel floor for an episode that did not dock.
  EXPECT_TRUE(std::isnan(episode.FuelFloor(0.01)));

  dynamics::TankerWrench nan = dynamics::TankerWrench::Zero();
  nan(2) = std::nan("");
  ConstantController broken(nan);
  episode.Reset(FarStart(), 1);
  FlyDockingEpisode(&episode, &broken, nullptr);
  EXPECT_EQ(episode.outcome(), dynamics::DockingOutcome::kNonFinite);
  EXPECT_EQ(episode.metrics().steps, 0);
  EXPECT_EQ(episode.state().time, 0.0);  // no step was taken
}

TEST(DockingEpisode, FaultsReachTheTruthAndTheControllerSeesTheMeasuredState) {
  dynamics::DockingScenarioSpec scenario;
  scenario.time_limit = 20;
  dynamics::FaultsSpec faults;
  faults.thrusters.thrust_scale.fill(0.5);
  faults.navigation.position_noise = 0.01;
  dynamics::TankerWrench push = dynamics::TankerWrench::Zero();
  push(0) = 20.0;
  DockingEpisode faulty(dynamics::TankerSpec(), scenario, faults, fdir::ThrusterFdirSpec());
  DockingEpisode nominal(dynamics::TankerSpec(), scenario, dynamics::FaultsSpec(), fdir::ThrusterFdirSpec());
  EXPECT_TRUE(faulty.navigated());
  EXPECT_FALSE(nominal.navigated());
  ConstantController a(push), b(push);
  faulty.Reset(FarStart(), 3);
  nominal.Reset(FarStart(), 3);
  FlyDockingEpisode(&faulty, &a, nullptr);
  FlyDockingEpisode(&nominal, &b, nullptr);
  // Half the thrust: half the effort, from the truth's thrusters.
  EXPECT_NEAR(faulty.metrics().control_effort, 0.5 * nominal.metrics().control_effort, 1e-9);
  // The controller of the navigated episode was shown a measured position, not the truth's;
  // without navigation errors it sees the truth.
  EXPECT_NE(a.last_seen.r_rsw, a.last_truth.r_rsw);
  EXPECT_EQ(b.last_seen.r_rsw, b.last_truth.r_rsw);
  EXPECT_EQ(b.last_seen.q_rsw_body.coeffs(), b.last_truth.q_rsw_body.coeffs());
}

TEST(DockingEpisode, ASavedEpisodeGoesOnBitIdentically) {
  dynamics::DockingScenarioSpec scenario;
  scenario.time_limit = 200;
  dynamics::FaultsSpec faults;
  faults.navigation.position_noise = 0.01;
  faults.navigation.rate_bias_deg_s = 0.01;
  dynamics::TankerWrench push = dynamics::TankerWrench::Zero();
  push(0) = 2.0;
  push(4) = 0.5;
  DockingEpisode a(dynamics::TankerSpec(), scenario, faults, fdir::ThrusterFdirSpec());
  a.Reset(FarStart(), 11);
  for (int k = 0; k < 30; ++k) a.Step(push);
  ASSERT_TRUE(a.running());
  StateWriter out("docking-episode-test");
  a.SaveMotion(&out);
  a.SaveJudge(&out);
  a.SaveNavigation(&out);
  DockingEpisode b(dynamics::TankerSpec(), scenario, faults, fdir::ThrusterFdirSpec());
  b.Reset(FarStart(), 99);  // another episode, overwritten by the load
  StateReader in(out.bytes(), "docking-episode-test");
  b.LoadMotion(&in);
  b.LoadJudge(&in);
  b.LoadNavigation(&in);
  in.Finish();
  EXPECT_EQ(a.measured().r_rsw, b.measured().r_rsw);
  for (int k = 30; k < 60; ++k) {
    a.Step(push);
    b.Step(push);
    ASSERT_EQ(a.state().r_rsw, b.state().r_rsw) << "step " << k;
    ASSERT_EQ(a.measured().w_body, b.measured().w_body) << "step " << k;
  }
  EXPECT_EQ(a.metrics().control_effort, b.metrics().control_effort);
  EXPECT_EQ(a.metrics().steps, b.metrics().steps);
}

// The slosh-load seam inside the episode: an MPC-only docking flown with the pendulum
// co-simulated outside the truth's step (the provider a CFD coupling takes the place of) follows
// the built-in coupled episode, closer at a finer substep.
TEST(DockingEpisode, AnOutsideSloshProviderFliesTheEpisode) {
  auto fly = [](double max_substep, bool outside, double* effort) {
    dynamics::TankerSpec vehicle;
    vehicle.slosh.fill = 0.5;
    vehicle.integrator.max_substep = max_substep;
    dynamics::DockingScenarioSpec scenario;
    scenario.time_limit = 300;
    DockingEpisode episode(vehicle, scenario, dynamics::FaultsSpec(), fdir::ThrusterFdirSpec());
    dynamics::testing::PendulumCoSimulation pendulum(episode.truth_model());
    if (outside) episode.SetSloshLoadProvider(&pendulum);
    Rng rng(21);
    episode.Reset(dynamics::SampleDockingInitialState(scenario, episode.model().orbit.mean_motion, &rng), 21);
    mpc::MpcDockingController mpc_only(mpc::MpcSpec(), mpc::AttitudeTrackerSpec(), scenario, episode.model());
    MeasuredStateController controller(&mpc_only);
    FlyDockingEpisode(&episode, &controller, nullptr);
    EXPECT_GT(pendulum.calls, outside ? 300 : -1);
    *effort = episode.metrics().control_effort;
    return episode.state();
  };
  double effort_builtin = 0, effort_outside = 0, effort_fine_builtin = 0, effort_fine_outside = 0;
  const dynamics::TankerState builtin = fly(0.1, false, &effort_builtin);
  const dynamics::TankerState outside = fly(0.1, true, &effort_outside);
  const dynamics::TankerState fine_builtin = fly(0.025, false, &effort_fine_builtin);
  const dynamics::TankerState fine_outside = fly(0.025, true, &effort_fine_outside);
  const double coarse = (builtin.r_rsw - outside.r_rsw).norm();
  const double fine = (fine_builtin.r_rsw - fine_outside.r_rsw).norm();
  std::printf("300 s of MPC-only flight: co-simulated vs coupled position difference %.3e m at 0.1 s, %.3e m "
              "at 0.025 s substeps; control effort %.3f vs %.3f N s at 0.1 s, %.3f vs %.3f N s at 0.025 s\n",
              coarse, fine, effort_outside, effort_builtin, effort_fine_outside, effort_fine_builtin);
  EXPECT_GT(coarse, 0.0);  // the provider, not the built-in pendulum, flew the outside episode
  // Closer at the finer substep, in the state and in the fuel the closed loop spends.
  EXPECT_LT(fine, coarse);
  EXPECT_LT(std::abs(effort_fine_outside - effort_fine_builtin), std::abs(effort_outside - effort_builtin));
}

// The thruster fault detection in the loop.

fdir::ThrusterFdirSpec FdirOff() {
  fdir::ThrusterFdirSpec off;
  off.enabled = false;
  return off;
}

// A +x push that needs thrusters 0 and 1 (docs/physics.md 3), no torque.
dynamics::TankerWrench ForwardPush() {
  dynamics::TankerWrench push = dynamics::TankerWrench::Zero();
  push(0) = 12.0;
  return push;
}

TEST(DockingEpisode, WithoutAFaultTheDetectionChangesNothing) {
  dynamics::DockingScenarioSpec scenario;
  scenario.time_limit = 120;
  dynamics::FaultsSpec faults;
  faults.navigation.velocity_noise = 0.0005;
  DockingEpisode on(dynamics::TankerSpec(), scenario, faults, fdir::ThrusterFdirSpec());
  DockingEpisode off(dynamics::TankerSpec(), scenario, faults, FdirOff());
  EXPECT_TRUE(on.fdir_enabled());
  EXPECT_FALSE(off.fdir_enabled());
  on.Reset(FarStart(), 3);
  off.Reset(FarStart(), 3);
  for (int k = 0; k < 120 && on.running(); ++k) {
    dynamics::TankerWrench w = ForwardPush();
    w(1) = 4.0 * std::sin(0.1 * k);
    on.Step(w);
    off.Step(w);
    ASSERT_EQ(dynamics::PackTankerState(on.state()), dynamics::PackTankerState(off.state())) << "step " << k;
  }
  EXPECT_FALSE(on.fault_report().detected);
  EXPECT_EQ(on.excluded_thrusters(), 0);
}

TEST(DockingEpisode, AFailedThrusterIsIsolatedItsValveShutAndTheAllocationFliesWithoutIt) {
  dynamics::DockingScenarioSpec scenario;
  scenario.time_limit = 200;
  dynamics::FaultsSpec faults;
  faults.thrusters.failed_off.push_back({0, NumberOrRange(20.0, 40.0)});
  DockingEpisode episode(dynamics::TankerSpec(), scenario, faults, fdir::ThrusterFdirSpec());
  episode.Reset(FarStart(), 5);
  const double failed_at = episode.truth_model().thruster_faults.failed_from[0];
  EXPECT_GE(failed_at, 20.0);
  EXPECT_LT(failed_at, 40.0);
  while (episode.running() && !episode.fault_report().isolated && episode.state().time < 150.0) {
    episode.Step(ForwardPush());
  }
  const fdir::ThrusterFaultReport& report = episode.fault_report();
  ASSERT_TRUE(report.isolated);
  EXPECT_EQ(report.thruster, 0);
  EXPECT_EQ(report.mode, fdir::ThrusterFaultMode::kFailedOff);
  EXPECT_GE(report.detected_s, failed_at);
  EXPECT_LE(report.isolated_s - failed_at, 5.0);
  EXPECT_EQ(episode.excluded_thrusters(), 1U << 0);
  EXPECT_EQ(episode.valves().closed_from(0), report.isolated_s + dynamics::ThrusterValves::kCloseDelay);
  episode.Step(ForwardPush());
  EXPECT_EQ(episode.last_step_output().allocated_on_time(0), 0.0);
  // A pure +x force needed thruster 0: the allocation reports what it could not give.
  EXPECT_GT(episode.unachieved_wrench()(0), 0.0);
  // Another episode starts healthy, its failure time drawn afresh.
  episode.Reset(FarStart(), 6);
  EXPECT_FALSE(episode.fault_report().detected);
  EXPECT_EQ(episode.excluded_thrusters(), 0);
  EXPECT_NE(episode.truth_model().thruster_faults.failed_from[0], failed_at);
}

TEST(DockingEpisode, ASavedEpisodeGoesOnWithItsDetectionAndValves) {
  dynamics::DockingScenarioSpec scenario;
  scenario.time_limit = 200;
  dynamics::FaultsSpec faults;
  faults.thrusters.failed_off.push_back({1, 10.0});
  DockingEpisode a(dynamics::TankerSpec(), scenario, faults, fdir::ThrusterFdirSpec());
  a.Reset(FarStart(), 1);
  for (int k = 0; k < 40; ++k) a.Step(ForwardPush());
  ASSERT_TRUE(a.fault_report().isolated);
  StateWriter out("docking-episode-test");
  a.SaveMotion(&out);
  a.SaveJudge(&out);
  a.SaveNavigation(&out);
  a.SaveFdir(&out);
  DockingEpisode b(dynamics::TankerSpec(), scenario, faults, fdir::ThrusterFdirSpec());
  b.Reset(FarStart(), 1);
  StateReader in(out.bytes(), "docking-episode-test");
  b.LoadMotion(&in);
  b.LoadJudge(&in);
  b.LoadNavigation(&in);
  b.LoadFdir(&in);
  in.Finish();
  EXPECT_EQ(b.excluded_thrusters(), a.excluded_thrusters());
  EXPECT_EQ(b.fault_report().thruster, 1);
  for (int k = 40; k < 80; ++k) {
    a.Step(ForwardPush());
    b.Step(ForwardPush());
    ASSERT_EQ(dynamics::PackTankerState(a.state()), dynamics::PackTankerState(b.state())) << "step " << k;
  }
}

}  // namespace
}  // namespace sloshdock::tasks
