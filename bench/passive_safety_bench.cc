// Speed of the passive-safety check the docking judge runs every control step
// (dynamics/docking/passive_safety.h): one orbit's free drift from a V-bar hold (clear, the whole
// orbit sampled), from an approach closing on the target (a sample inside ends it), from a drift
// that grazes the sphere 20 um outside it (the undecided intervals halved), and from a far state.
#include <benchmark/benchmark.h>

#include "sloshdock/dynamics/docking/passive_safety.h"
#include "sloshdock/dynamics/orbit/orbit.h"

namespace {

using namespace sloshdock::dynamics;

void DriftBenchmark(benchmark::State& bench, const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  const double n = BuildOrbitModel(OrbitSpec(), "orbit").mean_motion;
  const PassiveSafetyCheck check = BuildPassiveSafetyCheck(n, 10.0, OrbitPeriod(n));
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

}  // namespace

BENCHMARK(VBarHold);
BENCHMARK(ClosingApproach);
BENCHMARK(GrazingPass);
BENCHMARK(FarDrift);
BENCHMARK_MAIN();
