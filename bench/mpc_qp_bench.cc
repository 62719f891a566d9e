// Docking-QP solve times: our Riccati interior point against Ipopt on the same problems, one core.
// Cold: the 200 docking QPs of MakeDockingQpSamples (every constraint type active somewhere). Warm:
// the re-plans of a closed-loop MPC run on the coupled slosh simulator, each warm-started from the
// previous solution shifted by one stage. Counters: median and 95th-percentile solve time [ms] and
// median iterations over the problems. Re-plan: whole MpcPlanner::Plan() calls (QP build + solve)
// of the quadratic planner and of the fuel-optimal guidance (mpc.input_cost l1), replayed on the
// states at which each re-planned while flying the same episodes, and their ratio.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/mpc/docking/docking_qp_samples.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"
#include "sloshdock/mpc/qp/ipopt_qp_solver.h"
#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

namespace {

using namespace sloshdock::mpc;

// The solver benchmarks time the quadratic planner's QPs (paper eq. 5).
MpcSpec QuadraticSpec() {
  MpcSpec spec;
  PinPreFuelGuidanceDefaults(&spec);
  return spec;
}

const std::vector<DockingQpSample>& Samples(int horizon) {
  static std::vector<DockingQpSample> n50 = MakeDockingQpSamples(200, 50, 2.0, 77, QuadraticSpec());
  static std::vector<DockingQpSample> n100 = MakeDockingQpSamples(200, 100, 2.0, 77, QuadraticSpec());
  return horizon == 50 ? n50 : n100;
}

const std::vector<DockingQp>& ClosedLoop(int horizon) {
  static std::vector<DockingQp> n50 = MakeClosedLoopDockingQps(200, 50, 5, QuadraticSpec());
  static std::vector<DockingQp> n100 = MakeClosedLoopDockingQps(200, 100, 5, QuadraticSpec());
  return horizon == 50 ? n50 : n100;
}

// The (time, state) of every re-plan of the MPC-only controller with `spec` over the episodes of
// seeds 5000-5004 at 50 % fill, each up to contact or 3000 s.
struct Replan {
  double t = 0.0;
  Vector6 s = Vector6::Zero();
};
std::vector<std::vector<Replan>> ReplanStates(const MpcSpec& spec) {
  const sloshdock::dynamics::TankerModel model =
      sloshdock::dynamics::BuildTankerModel(sloshdock::dynamics::TankerSpec());
  const sloshdock::dynamics::DockingScenarioSpec scenario;
  std::vector<std::vector<Replan>> episodes;
  for (std::uint64_t seed = 5000; seed < 5005; ++seed) {
    sloshdock::Rng rng(seed);
    sloshdock::dynamics::TankerState state =
        sloshdock::dynamics::SampleDockingInitialState(scenario, model.orbit.mean_motion, &rng);
    MpcDockingController controller(spec, AttitudeTrackerSpec(), scenario, model);
    controller.Reset(state);
    sloshdock::dynamics::TankerStepOutput out;
    std::vector<Replan> replans;
    const Eigen::Vector3d docked = sloshdock::dynamics::DockedPosition(scenario);
    while (state.time < 3000.0 && (state.r_rsw - docked).norm() > 0.2) {
      Replan r;
      r.t = state.time;
      r.s << state.r_rsw, state.v_rsw;
      if (controller.planner().ReplanDue(state.time, r.s)) {
        replans.push_back(r);
      }
      sloshdock::dynamics::StepTanker(model, controller.Act(state), &state, &out);
    }
    episodes.push_back(std::move(replans));
  }
  return episodes;
}

// Wall time [ms] of every Plan() after the first of each episode, replayed on a fresh planner.
std::vector<double> ReplanMilliseconds(const MpcSpec& spec, const std::vector<std::vector<Replan>>& episodes) {
  const sloshdock::dynamics::TankerModel model =
      sloshdock::dynamics::BuildTankerModel(sloshdock::dynamics::TankerSpec());
  std::vector<double> ms;
  for (const std::vector<Replan>& replans : episodes) {
    MpcPlanner planner(spec, sloshdock::dynamics::DockingScenarioSpec(), model.total_mass,
                       model.orbit.mean_motion);
    for (std::size_t i = 0; i < replans.size(); ++i) {
      const auto start = std::chrono::steady_clock::now();
      planner.Plan(replans[i].t, replans[i].s);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (i > 0) ms.push_back(1e3 * seconds);
    }
  }
  return ms;
}

double Percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  const std::size_t index = static_cast<std::size_t>(fraction * (values.size() - 1) + 0.5);
  return values[index];
}

void Report(benchmark::State& state, const std::vector<double>& ms, const std::vector<double>& iterations,
            int failures) {
  state.counters["median_ms"] = Percentile(ms, 0.5);
  state.counters["p95_ms"] = Percentile(ms, 0.95);
  state.counters["median_iterations"] = Percentile(iterations, 0.5);
  state.counters["problems"] = static_cast<double>(ms.size());
  state.counters["not_solved"] = failures;
}

// Times Setup-free solves: the solver is set up once per problem outside the timed region for
// cold runs (Setup allocates; an MPC does it once), and the timed part is UpdateProblem + Solve.
template <typename Solver, typename Settings>
void Cold(benchmark::State& state, const Settings& settings) {
  const int horizon = static_cast<int>(state.range(0));
  const auto& samples = Samples(horizon);
  std::vector<double> ms, iterations;
  int failures = 0;
  for (auto _ : state) {
    ms.clear();
    iterations.clear();
    failures = 0;
    double total = 0.0;
    for (const DockingQpSample& sample : samples) {
      Solver solver;
      solver.Setup(sample.qp, settings);
      const auto start = std::chrono::steady_clock::now();
      solver.UpdateProblem(sample.qp);
      const QpResult result = solver.Solve();
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      total += seconds;
      ms.push_back(1e3 * seconds);
      iterations.push_back(result.iterations);
      failures += result.status == QpStatus::kSolved ? 0 : 1;
    }
    state.SetIterationTime(total);
  }
  Report(state, ms, iterations, failures);
}

template <typename Solver, typename Settings>
void Warm(benchmark::State& state, Settings settings, bool warm) {
  const int horizon = static_cast<int>(state.range(0));
  const auto& sequence = ClosedLoop(horizon);
  std::vector<double> ms, iterations;
  int failures = 0;
  for (auto _ : state) {
    ms.clear();
    iterations.clear();
    failures = 0;
    double total = 0.0;
    Solver solver;
    solver.Setup(sequence[0], settings);
    solver.Solve();
    OcpQpSolution<6, 3> shifted;
    for (std::size_t i = 1; i < sequence.size(); ++i) {
      const auto start = std::chrono::steady_clock::now();
      if (warm) ShiftSolution(solver.solution(), &shifted);
      solver.UpdateProblem(sequence[i]);
      if (warm) solver.WarmStart(shifted);
      const QpResult result = solver.Solve();
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      total += seconds;
      ms.push_back(1e3 * seconds);
      iterations.push_back(result.iterations);
      failures += result.status == QpStatus::kSolved ? 0 : 1;
    }
    state.SetIterationTime(total);
  }
  Report(state, ms, iterations, failures);
}

// The quadratic planner and the default guidance (l1) re-planning along their own flights; the
// ratio is of the medians (l1 / quadratic), both measured in this process.
void BM_PlannerReplan(benchmark::State& state) {
  static const std::vector<std::vector<Replan>> quadratic_states = ReplanStates(QuadraticSpec());
  static const std::vector<std::vector<Replan>> l1_states = ReplanStates(MpcSpec());
  std::vector<double> quadratic, l1;
  for (auto _ : state) {
    quadratic = ReplanMilliseconds(QuadraticSpec(), quadratic_states);
    l1 = ReplanMilliseconds(MpcSpec(), l1_states);
    double total = 0.0;
    for (double v : quadratic) total += v;
    for (double v : l1) total += v;
    state.SetIterationTime(1e-3 * total);
  }
  state.counters["quadratic_median_ms"] = Percentile(quadratic, 0.5);
  state.counters["quadratic_p95_ms"] = Percentile(quadratic, 0.95);
  state.counters["quadratic_replans"] = static_cast<double>(quadratic.size());
  state.counters["l1_median_ms"] = Percentile(l1, 0.5);
  state.counters["l1_p95_ms"] = Percentile(l1, 0.95);
  state.counters["l1_replans"] = static_cast<double>(l1.size());
  state.counters["l1_over_quadratic_median"] = Percentile(l1, 0.5) / Percentile(quadratic, 0.5);
}

IpoptQpSettings IpoptBaseline(bool warm) {
  IpoptQpSettings settings;  // the "tuned" settings of docs/mpc.md, "Reference solver figures"
  settings.tolerance = 1e-9;
  settings.warm_start = warm;
  return settings;
}

void BM_RiccatiCold(benchmark::State& s) { Cold<RiccatiIpmSolver<6, 3>>(s, IpmSettings()); }
void BM_IpoptCold(benchmark::State& s) { Cold<IpoptOcpQpSolver<6, 3>>(s, IpoptBaseline(false)); }
void BM_RiccatiClosedLoopCold(benchmark::State& s) { Warm<RiccatiIpmSolver<6, 3>>(s, IpmSettings(), false); }
void BM_RiccatiClosedLoopWarm(benchmark::State& s) { Warm<RiccatiIpmSolver<6, 3>>(s, IpmSettings(), true); }
void BM_IpoptClosedLoopCold(benchmark::State& s) { Warm<IpoptOcpQpSolver<6, 3>>(s, IpoptBaseline(false), false); }
void BM_IpoptClosedLoopWarm(benchmark::State& s) { Warm<IpoptOcpQpSolver<6, 3>>(s, IpoptBaseline(true), true); }

BENCHMARK(BM_PlannerReplan)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RiccatiCold)->Arg(50)->Arg(100)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IpoptCold)->Arg(50)->Arg(100)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RiccatiClosedLoopCold)->Arg(50)->Arg(100)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RiccatiClosedLoopWarm)->Arg(50)->Arg(100)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IpoptClosedLoopCold)->Arg(50)->Arg(100)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IpoptClosedLoopWarm)->Arg(50)->Arg(100)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
