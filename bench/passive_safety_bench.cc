// Speed of the passive-safety check the docking judge runs every control step
// (dynamics/docking/passive_safety.h): one orbit's free drift from a V-bar hold (clear, the whole
// orbit sampled), from an approach closing on the target (a sample inside ends it), from a drift
// that grazes the sphere 20 um outside it (the undecided intervals halved), from a far state, a
// hold 0.5 m outside the sphere, and the mean over random states of an approach.
#include <benchmark/benchmark.h>

#include <vector>

#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/docking/passive_safety.h"
#include "sloshdock/dynamics/orbit/orbit.h"

namespace {

using namespace sloshdock::dynamics;

PassiveSafetyCheck OneOrbitCheck() {
  const double n = BuildOrbitModel(OrbitSpec(), "orbit").mean_motion;
  return BuildPassiveSafetyCheck(n, 10.0, OrbitPeriod(n));
}

void DriftBenchmark(benchmark::State& bench, const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  for (auto _ : bench) benchmark::DoNotOptimize(DriftStaysClear(check, r, v));
}

void VBarHold(benchmark::State& bench) {
  DriftBenchmark(bench, Eigen::Vector3d(0.0, -20.0, 0.0), Eigen::Vector3d::Zero());
}
void ClosingApproach(benchmark::State& bench) {
  DriftBenchmark(bench, Eigen::Vector3d(0.0, -15.0, 0.5), Eigen::Vector3d(0.0, 0.05, 0.0));
}
void GrazingPass(benchmark::State& bench) {
  DriftBenchmark(bench, Eigen::Vector3d(0.0, -10.00002, 50.0), Eigen::Vector3d::Zero());
}
void FarDrift(benchmark::State& bench) {
  DriftBenchmark(bench, Eigen::Vector3d(40.0, -90.0, 8.0), Eigen::Vector3d(0.03, -0.02, 0.01));
}

void HoldOutsideTheSphere(benchmark::State& bench) {
  DriftBenchmark(bench, Eigen::Vector3d(0.0, -10.5, 0.0), Eigen::Vector3d::Zero());
}

// States of an approach: within 10 m of V-bar radially, 5 m out of plane, 12-90 m behind, moving
// up to 0.05 m/s per axis; the verdicts of both kinds, counted.
void ApproachStates(benchmark::State& bench) {
  const PassiveSafetyCheck check = OneOrbitCheck();
  sloshdock::Rng rng(7);
  std::vector<Eigen::Vector3d> positions, velocities;
  for (int i = 0; i < 256; ++i) {
    positions.emplace_back(rng.Uniform(-10.0, 10.0), rng.Uniform(-90.0, -12.0), rng.Uniform(-5.0, 5.0));
    velocities.emplace_back(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05));
  }
  std::size_t i = 0;
  long clear = 0, states = 0;
  for (auto _ : bench) {
    clear += DriftStaysClear(check, positions[i], velocities[i]) ? 1 : 0;
    ++states;
    i = (i + 1) % positions.size();
  }
  bench.counters["clear_share"] = static_cast<double>(clear) / states;
}

}  // namespace

BENCHMARK(HoldOutsideTheSphere);
BENCHMARK(ApproachStates);
BENCHMARK(VBarHold);
BENCHMARK(ClosingApproach);
BENCHMARK(GrazingPass);
BENCHMARK(FarDrift);
BENCHMARK_MAIN();
