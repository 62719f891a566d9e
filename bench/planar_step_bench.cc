// One control step (0.1 s) of the planar lab platform: PWM allocation, thrust windows with the
// actuation delay, RK4 over every window with the motion-capture frame fit, and the noisy
// measurement, with the floor slope on. Reports steps per second (items/s) and the heap
// allocations per step, which must be zero.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/planar/planar_platform.h"

// Counts every heap allocation of the program, to show that a step makes none. (GCC 12 takes
// the malloc/free pair of a replaced operator new/delete for a mismatch once they are inlined.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace sloshdock::dynamics {
namespace {

// The lab scenario of docs/physics.md section 6 with a fixed slope, so every effect is active.
PlanarPlatformSpec LabSpec(PlanarActuation actuation) {
  PlanarPlatformSpec spec;
  spec.lab_effects.slope_mode = PlanarSlopeMode::kFixed;
  spec.lab_effects.slope_direction_deg = 30.0;
  spec.actuation = actuation;
  return spec;
}

// A command that changes every step, so that the allocation and windows vary as in control.
Eigen::Vector3d Command(const PlanarThrusterLayout& layout, long k) {
  const double phase = 0.37 * static_cast<double>(k % 1000);
  const Eigen::Vector3d action(0.6 * std::cos(phase), 0.5 * std::sin(1.3 * phase),
                               0.4 * std::sin(0.7 * phase));
  return action.cwiseProduct(layout.wrench_limit);
}

void RunSteps(benchmark::State& bench, PlanarActuation actuation, bool measure) {
  const PlanarPlatformModel model(LabSpec(actuation));
  Rng rng(42);
  PlanarPlatformState state;
  PlanarVector x0;
  x0 << 0.5, -0.3, 0.4, 0.02, -0.01, 0.05;
  ResetPlanarPlatformState(model, x0, &rng, &state);
  PlanarStepOutput out;
  PlanarMeasurement measurement;
  long k = 0;
  long substeps = 0;
  const long allocations_before = g_allocations.load();
  for (auto _ : bench) {
    if (measure) MeasurePlanarPlatform(model, state, &rng, &measurement);
    StepPlanarPlatform(model, Command(model.layout(), k++), &state, &out);
    substeps += out.substeps;
    // Stay on the floor: restart the episode every 60 s of simulated time.
    if (state.time > 60.0) ResetPlanarPlatformState(model, x0, &rng, &state);
    benchmark::DoNotOptimize(state.x.data());
    benchmark::DoNotOptimize(measurement.pose.data());
  }
  const long allocations = g_allocations.load() - allocations_before;
  bench.SetItemsProcessed(bench.iterations());
  bench.counters["allocs_per_step"] =
      benchmark::Counter(static_cast<double>(allocations) / bench.iterations());
  bench.counters["substeps_per_step"] =
      benchmark::Counter(static_cast<double>(substeps) / bench.iterations());
}

// The benchmark of record: thrusters and every lab effect on, measurement included.
void BM_PlanarControlStepLab(benchmark::State& bench) {
  RunSteps(bench, PlanarActuation::kThrusters, true);
}
BENCHMARK(BM_PlanarControlStepLab);

// The step alone (no measurement), and with ideal actuation, for comparison.
void BM_PlanarStepThrusters(benchmark::State& bench) {
  RunSteps(bench, PlanarActuation::kThrusters, false);
}
BENCHMARK(BM_PlanarStepThrusters);

void BM_PlanarStepIdeal(benchmark::State& bench) {
  RunSteps(bench, PlanarActuation::kIdeal, false);
}
BENCHMARK(BM_PlanarStepIdeal);

}  // namespace
}  // namespace sloshdock::dynamics

BENCHMARK_MAIN();
