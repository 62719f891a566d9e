// The thruster fault detector against the coupled truth: it sees only the navigated state and
// the on-times the nominal allocation commanded, and must stay silent on a healthy vehicle
// under navigation noise and slosh, and name the failed-off or stuck-on thruster (and tell the
// two thrusters of a pair apart) when one fails.
#include "sloshdock/fdir/thruster_fault_detector.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/dynamics/thrusters/pwm_allocation.h"

namespace sloshdock::fdir {
namespace {

using dynamics::FaultsSpec;
using dynamics::TankerModel;
using dynamics::TankerState;

// The navigation errors of configs/faults/robustness/navigation_noise.yaml.
dynamics::NavigationErrorSpec NavigationNoise() {
  dynamics::NavigationErrorSpec n;
  n.position_noise = 0.01;
  n.velocity_noise = 0.001;
  n.attitude_noise_deg = 0.05;
  n.rate_noise_deg_s = 0.005;
  n.position_bias = 0.01;
  n.velocity_bias = 0.0005;
  n.attitude_bias_deg = 0.05;
  n.rate_bias_deg_s = 0.002;
  return n;
}

TankerModel NominalModel(double fill) {
  dynamics::TankerSpec spec;
  spec.slosh.fill = fill;
  return dynamics::BuildTankerModel(spec);
}

struct Flight {
  ThrusterFaultReport report;
  double first_firing_s = -1.0;  // start of the first step that showed the fault [s]
  double max_statistic = 0.0;    // the largest CUSUM value seen [-]
};

// Flies `steps` control steps of a docking-like command on the truth with `faults`, measured
// through its navigation errors, with the detector on the nominal model: every 20 s a 3 s burn
// of a random force up to 8 N per body axis, coasting between (the bang-coast of the fuel-optimal
// guidance), and an attitude hold (rate damping plus a random torque up to 1 N m, redrawn every
// 5 s). `watched`: the failed-off thruster whose first firing after its failure is recorded
// (-1: none).
Flight Fly(double fill, const FaultsSpec& faults, int steps, std::uint64_t seed, int watched,
           std::optional<std::string>* saved_midway = nullptr, int save_at = -1) {
  const TankerModel nominal = NominalModel(fill);
  const TankerModel truth = dynamics::BuildTruthTankerModel(nominal.spec, faults);
  const double dt = nominal.spec.integrator.control_step;
  ThrusterFaultDetector detector(ThrusterFdirSpec{}, nominal);
  dynamics::NavigationErrors navigation(faults.navigation, seed);
  Rng rng(seed);
  TankerState state;
  state.r_rsw = Eigen::Vector3d(0.0, -50.0, 0.0);
  TankerState measured_before = navigation.Measure(state);
  dynamics::TankerWrench wrench = dynamics::TankerWrench::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  Flight flight;
  for (int k = 0; k < steps; ++k) {
    if (k % 20 == 0) {
      for (int j = 0; j < 3; ++j) wrench(j) = rng.Uniform(-8.0, 8.0);
    }
    if (k % 20 == 3) wrench.head<3>().setZero();
    if (k % 5 == 0) {
      for (int j = 0; j < 3; ++j) torque(j) = rng.Uniform(-1.0, 1.0);
    }
    for (int j = 0; j < 3; ++j) wrench(3 + j) = std::clamp(torque(j) - 300.0 * state.w_body(j), -4.0, 4.0);
    dynamics::PwmCommand<6, 12> commanded;
    dynamics::AllocatePwm(nominal.thrusters, wrench, dt, &commanded);
    dynamics::TankerStepOutput out;
    dynamics::StepTanker(truth, wrench, &state, &out);
    const TankerState measured_after = navigation.Measure(state);
    detector.Update(measured_before, measured_after, commanded.on_time);
    measured_before = measured_after;
    // The failed thruster's first firing that shows: at least 30 % of the step (a pulse of the
    // minimum impulse bit moves the vehicle less than the navigation noise does).
    if (watched >= 0 && flight.first_firing_s < 0.0 && state.time > faults.thrusters.failed_off[0].from.low &&
        commanded.on_time(watched) >= 0.3 * dt) {
      flight.first_firing_s = state.time - dt;
    }
    for (double g : detector.statistics()) flight.max_statistic = std::max(flight.max_statistic, g);
    if (saved_midway != nullptr && k == save_at) *saved_midway = detector.SaveState();
  }
  flight.report = detector.report();
  return flight;
}

TEST(ThrusterFaultDetector, AHealthyVehicleUnderNavigationNoiseAndSloshRaisesNoAlarm) {
  FaultsSpec faults;
  faults.navigation = NavigationNoise();
  for (double fill : {0.1, 0.5, 0.9}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Flight flight = Fly(fill, faults, 600, seed, -1);
      EXPECT_FALSE(flight.report.detected) << "fill " << fill << ", seed " << seed;
      // With a margin: the statistics fall under every wrong explanation.
      EXPECT_LT(flight.max_statistic, ThrusterFdirSpec{}.detection_threshold / 2.0)
          << "fill " << fill << ", seed " << seed;
    }
  }
}

// Isolations among 30 healthy 150 s flights under random full-range commands redrawn every
// step (an untrained policy's exploration), at 10, 50 and 90 % fill.
int IsolationsUnderRandomCommands(const ThrusterFdirSpec& spec) {
  int isolated = 0;
  for (double fill : {0.1, 0.5, 0.9}) {
    const TankerModel model = NominalModel(fill);
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      ThrusterFaultDetector detector(spec, model);
      Rng rng(100 + seed);
      const double scale = 0.1 + 0.1 * static_cast<double>(seed);
      TankerState state;
      state.r_rsw = Eigen::Vector3d(0.0, -50.0, 0.0);
      for (int k = 0; k < 150; ++k) {
        dynamics::TankerWrench wrench;
        for (int j = 0; j < 6; ++j) wrench(j) = scale * rng.Uniform(-1.0, 1.0) * model.thrusters.wrench_limit(j);
        const TankerState before = state;
        dynamics::TankerStepOutput out;
        dynamics::StepTanker(model, wrench, &state, &out);
        detector.Update(before, state, out.allocated_on_time);
      }
      isolated += detector.report().isolated ? 1 : 0;
    }
  }
  return isolated;
}

TEST(ThrusterFaultDetector, RandomFullRangeCommandsRaiseNoAlarmBecauseTheTestPausesInASpin) {
  // Such commands spin the tanker to 10-20 deg/s, where the liquid's loads on the hub reach
  // several newtons; the test pauses above max_rate_deg_s. Without the pause it isolates
  // healthy thrusters.
  EXPECT_EQ(IsolationsUnderRandomCommands(ThrusterFdirSpec{}), 0);
  ThrusterFdirSpec never_paused;
  never_paused.max_rate_deg_s = 360.0;
  EXPECT_GT(IsolationsUnderRandomCommands(never_paused), 3);
}

TEST(ThrusterFaultDetector, EveryFailedOffThrusterIsIsolatedSoonAfterItIsCommanded) {
  std::vector<double> delays;
  for (int thruster = 0; thruster < 12; ++thruster) {
    FaultsSpec faults;
    faults.navigation = NavigationNoise();
    faults.thrusters.failed_off.push_back({thruster, 20.0});
    const Flight flight = Fly(0.5, faults, 400, 100 + thruster, thruster);
    ASSERT_TRUE(flight.report.isolated) << "thruster " << thruster;
    EXPECT_EQ(flight.report.thruster, thruster);
    EXPECT_EQ(flight.report.mode, ThrusterFaultMode::kFailedOff) << "thruster " << thruster;
    EXPECT_GE(flight.report.detected_s, 20.0) << "thruster " << thruster;
    EXPECT_LE(flight.report.isolated_s - flight.report.detected_s, 5.0) << "thruster " << thruster;
    delays.push_back(flight.report.detected_s - flight.first_firing_s);
  }
  // Detection after the failed thruster's first firing of at least 30 % of a step: the median
  // within 5 s (the target of docs/robustness.md).
  std::sort(delays.begin(), delays.end());
  std::string listed;
  for (double d : delays) listed += " " + FormatNumber(d);
  EXPECT_LE(0.5 * (delays[5] + delays[6]), 5.0) << "delays [s]:" << listed;
  RecordProperty("detection_delays_s", listed);
}

TEST(ThrusterFaultDetector, AStuckOnThrusterIsIsolatedAsStuckOn) {
  for (int thruster : {0, 1, 5, 10}) {
    FaultsSpec faults;
    faults.navigation = NavigationNoise();
    faults.thrusters.stuck_on.push_back({thruster, 30.0, 90.0});
    const Flight flight = Fly(0.5, faults, 120, 200 + thruster, -1);
    ASSERT_TRUE(flight.report.isolated) << "thruster " << thruster;
    EXPECT_EQ(flight.report.thruster, thruster);
    EXPECT_EQ(flight.report.mode, ThrusterFaultMode::kStuckOn) << "thruster " << thruster;
    EXPECT_LE(flight.report.detected_s - 30.0, 2.0) << "thruster " << thruster;
  }
}

TEST(ThrusterFaultDetector, SaveAndLoadContinueIdentically) {
  FaultsSpec faults;
  faults.navigation = NavigationNoise();
  faults.thrusters.failed_off.push_back({6, 40.0});
  std::optional<std::string> saved;
  Fly(0.3, faults, 30, 7, -1, &saved, 29);
  ASSERT_TRUE(saved.has_value());
  const TankerModel nominal = NominalModel(0.3);
  ThrusterFaultDetector restored(ThrusterFdirSpec{}, nominal);
  restored.LoadState(*saved);
  EXPECT_EQ(restored.SaveState(), *saved);
  std::string corrupt = *saved;
  corrupt.resize(corrupt.size() - 3);
  EXPECT_THROW(restored.LoadState(corrupt), InputError);
  EXPECT_EQ(restored.SaveState(), *saved);  // a refused state changes nothing
}

TEST(ThrusterFaultDetector, DisabledItNeverAlarms) {
  FaultsSpec faults;
  faults.thrusters.failed_off.push_back({0, 0.0});
  const TankerModel nominal = NominalModel(0.5);
  ThrusterFdirSpec spec;
  spec.enabled = false;
  ThrusterFaultDetector detector(spec, nominal);
  TankerState a, b;
  b.time = 1.0;
  b.v_rsw = Eigen::Vector3d(1.0, 0.0, 0.0);
  Eigen::Matrix<double, 12, 1> on = Eigen::Matrix<double, 12, 1>::Constant(0.5);
  for (int k = 0; k < 10; ++k) detector.Update(a, b, on);
  EXPECT_FALSE(detector.report().detected);
}

TEST(ThrusterFdirSpec, BadValuesNameTheFieldAndTheSectionRoundTrips) {
  ThrusterFdirSpec spec;
  spec.detection_threshold = 0.5;
  EXPECT_THAT([&] { ValidateThrusterFdirSpec(spec); },
              ::testing::ThrowsMessage<InputError>(
                  "field 'fdir.detection_threshold' = 0.5 is out of range: allowed [1, 1e+06]"));
  ThrusterFdirSpec changed;
  changed.enabled = false;
  changed.force_disturbance = 0.25;
  ThrusterFdirSpec back;
  const ConfigNode root = ConfigNode::Parse(ThrusterFdirSpecToYaml(changed), "test");
  ReadThrusterFdirSpec(root, &back);
  root.RequireAllKeysUsed();
  EXPECT_EQ(ThrusterFdirSpecToYaml(back), ThrusterFdirSpecToYaml(changed));
  EXPECT_FALSE(back.enabled);
  EXPECT_THAT([] {
    ThrusterFdirSpec s;
    ReadThrusterFdirSpec(ConfigNode::Parse("fdir:\n  velocity_increment_noise: -1\n", "test"), &s);
  }, ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("fdir.velocity_increment_noise")));
}

}  // namespace
}  // namespace sloshdock::fdir
