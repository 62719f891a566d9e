// Speed of the coupled tanker dynamics: one control step of the coupled model (1 s, 10 RK4
// substeps, PWM thrusters), the same with the acceleration-law and quadratic damping terms
// (c ~ a^p, evaluated once per step; the quadratic hinge damping, once per derivative), one bare
// RK4 substep, and the rigid-liquid step as the in-process baseline.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sloshdock/dynamics/rk4.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"

// Heap allocations in this program, to show that a step allocates nothing (docs/design.md rule 1).
static std::atomic<long> g_allocations{0};

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace sloshdock::dynamics;

TankerState BenchState() {
  TankerState state;
  state.r_rsw = Eigen::Vector3d(10.0, -60.0, 2.0);
  state.w_body = Eigen::Vector3d(0.01, -0.02, 0.03);
  state.pendulum_direction_body = Eigen::Vector3d(-0.94, 0.34, 0.0).normalized();
  return state;
}

TankerWrench BenchCommand() {
  TankerWrench command;
  command << 3.0, -1.0, 0.5, 0.2, -0.4, 0.1;  // a mixed wrench that fires several thrusters
  return command;
}

void StepBenchmark(benchmark::State& bench, SloshModelKind slosh_model, double damping_exponent = -1.0,
                   double quadratic_damping = -1.0) {
  TankerSpec spec;
  spec.slosh.model = slosh_model;
  spec.slosh.damping_exponent = damping_exponent;
  spec.slosh.quadratic_damping = quadratic_damping;
  const TankerModel model = BuildTankerModel(spec);
  TankerState state = BenchState();
  const TankerState start = state;
  TankerStepOutput out;
  long substeps = 0;
  const long allocations_before = g_allocations.load();
  for (auto _ : bench) {
    StepTanker(model, BenchCommand(), &state, &out);
    substeps += out.substeps;
    // Stay in the same regime: restart the episode every 1000 steps.
    if (state.time > 1000.0) state = start;
    benchmark::DoNotOptimize(state);
  }
  bench.counters["substeps_per_s"] =
      benchmark::Counter(static_cast<double>(substeps), benchmark::Counter::kIsRate);
  bench.counters["allocations_per_step"] = benchmark::Counter(
      static_cast<double>(g_allocations.load() - allocations_before),
      benchmark::Counter::kAvgIterations);
}

void BM_CoupledTankerControlStep(benchmark::State& bench) {
  StepBenchmark(bench, SloshModelKind::kCoupled);
}
BENCHMARK(BM_CoupledTankerControlStep);

void BM_CoupledTankerControlStepDampingLaw(benchmark::State& bench) {
  StepBenchmark(bench, SloshModelKind::kCoupled, 0.5);
}
BENCHMARK(BM_CoupledTankerControlStepDampingLaw);

// The CFD-calibrated model's linear + quadratic hinge damping (a norm per derivative).
void BM_CoupledTankerControlStepQuadraticDamping(benchmark::State& bench) {
  StepBenchmark(bench, SloshModelKind::kCoupled, -1.0, 0.7);
}
BENCHMARK(BM_CoupledTankerControlStepQuadraticDamping);

void BM_RigidLiquidTankerControlStep(benchmark::State& bench) {
  StepBenchmark(bench, SloshModelKind::kRigid);
}
BENCHMARK(BM_RigidLiquidTankerControlStep);

// One RK4 substep of the coupled equations (four derivative evaluations and the projection).
void BM_CoupledTankerRk4Substep(benchmark::State& bench) {
  TankerSpec spec;
  const TankerModel model = BuildTankerModel(spec);
  TankerVector x = PackTankerState(BenchState());
  const TankerWrench wrench = BenchCommand();
  for (auto _ : bench) {
    Rk4Step(&x, 0.1, [&](const TankerVector& s, TankerVector* dx) {
      TankerDerivative(model, s, wrench, dx, nullptr);
    });
    ProjectTankerConstraints(model, &x);
    benchmark::DoNotOptimize(x);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_CoupledTankerRk4Substep);

}  // namespace

BENCHMARK_MAIN();
