// The cost of the thruster fault detection against the control step it rides on, single thread:
// the MPC-only controller flying docking episodes (command, truth step, measurement, judge) with
// the detection off (the baseline, same process) and on, and the detector's update alone.
//
//   build/bench/fdir_bench
//
// The detection's share of a control step is (on - off) / off, and update / off.
#include <benchmark/benchmark.h>

#include <memory>

#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/fdir/thruster_fault_detector.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"
#include "sloshdock/tasks/docking_episode.h"

namespace {

using namespace sloshdock;

// Control steps of MPC-only docking at 50 % fill under navigation noise; a new episode (untimed)
// whenever one ends.
void ControlSteps(benchmark::State& bench, bool fdir_on) {
  dynamics::TankerSpec vehicle;
  vehicle.slosh.fill = 0.5;
  const dynamics::DockingScenarioSpec scenario;
  dynamics::FaultsSpec faults;
  faults.navigation.velocity_noise = 0.001;
  faults.navigation.rate_noise_deg_s = 0.005;
  fdir::ThrusterFdirSpec fdir;
  fdir.enabled = fdir_on;
  tasks::DockingEpisode episode(vehicle, scenario, faults, fdir);
  std::unique_ptr<mpc::MpcDockingController> controller;
  std::uint64_t seed = 1;
  const auto start = [&] {
    Rng rng(seed);
    episode.Reset(dynamics::SampleDockingInitialState(scenario, episode.model().orbit.mean_motion, &rng), seed);
    controller = std::make_unique<mpc::MpcDockingController>(mpc::MpcSpec(), mpc::AttitudeTrackerSpec(), scenario,
                                                             episode.model());
    controller->Reset(episode.measured());
    ++seed;
  };
  start();
  for (auto _ : bench) {
    episode.Step(controller->Act(episode.measured()));
    if (!episode.running()) {
      bench.PauseTiming();
      start();
      bench.ResumeTiming();
    }
  }
  bench.SetItemsProcessed(bench.iterations());
}

void BM_ControlStepFdirOff(benchmark::State& bench) { ControlSteps(bench, false); }
void BM_ControlStepFdirOn(benchmark::State& bench) { ControlSteps(bench, true); }

// The detector's update alone, on a step of a coasting tanker with thrusters commanded.
void BM_DetectorUpdate(benchmark::State& bench) {
  dynamics::TankerSpec spec;
  spec.slosh.fill = 0.5;
  const dynamics::TankerModel model = dynamics::BuildTankerModel(spec);
  fdir::ThrusterFaultDetector detector(fdir::ThrusterFdirSpec(), model);
  dynamics::TankerState before;
  before.r_rsw = Eigen::Vector3d(1.0, -40.0, 0.5);
  dynamics::TankerWrench wrench;
  wrench << 3.0, -2.0, 1.0, 0.2, -0.1, 0.3;
  dynamics::TankerState after = before;
  dynamics::TankerStepOutput out;
  dynamics::StepTanker(model, wrench, &after, &out);
  for (auto _ : bench) {
    detector.Update(before, after, out.allocated_on_time);
    benchmark::DoNotOptimize(detector.statistics());
  }
  bench.SetItemsProcessed(bench.iterations());
  // 0: every update ran the whole test (an isolation would end the work early).
  bench.counters["isolated"] = detector.report().isolated ? 1.0 : 0.0;
}

BENCHMARK(BM_ControlStepFdirOff)->MinTime(3.0);
BENCHMARK(BM_ControlStepFdirOn)->MinTime(3.0);
BENCHMARK(BM_DetectorUpdate);

}  // namespace

BENCHMARK_MAIN();
