// The Riccati interior-point QP solver on the reference docking QP (docs/mpc.md, "Reference solver
// figures"): CW translation (n = 1.0831e-3 rad/s, 400 kg) with an exact zero-order hold (matrix
// exponential), dt = 2 s, N = 50 and 100; cost Q = diag(1,1,1,10,10,10) 1e-2, R = 0.1 I, terminal
// 10 Q; |u_i| <= 10 N; 14 rows per stage 1..N: position box (3 ranged rows), approach cone |x|, |z|
// <= tan(40 deg)(y + 1) (4 half-spaces), a keep-out half-space n'r >= 10 m along the initial line
// of sight over the first 50 s of the approach, and |v_i| <= 0.3 m/s (6 rows).
//
// Modes (each timing is UpdateVectors + WarmStart + Solve of one problem):
//   Cold/N          200 samples of x0 near (-60, 80, 20) m at rest (0.1 m, 1 mm/s), cold starts
//   WarmSamples/N   the same samples chained, each warm-started from the previous solution
//   ColdReceding/N  a receding-horizon sequence of 150 problems (x0 = previous x1 + 5 cm,
//                   2 mm/s noise; 300 s of the approach, the keep-out active for 50 s)
//   WarmReceding/N  the same sequence warm-started from the shifted previous solution
// Counters: median and p95 of the per-solve wall time [ms], mean and median iterations, the
// share of solves with status solved, and heap allocations per solve (must be 0).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "sloshdock/mpc/docking/reference_docking_qp.h"
#include "sloshdock/mpc/qp/riccati_ipm_solver.h"

// Counts heap allocations (Eigen and C++ both allocate through malloc) while enabled.
namespace {
std::atomic<bool> g_count{false};
std::atomic<long> g_allocations{0};
}  // namespace
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
extern "C" void* __libc_malloc(std::size_t size) noexcept;
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_count.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace sloshdock::mpc {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 Center() {
  Vec6 x0;
  x0 << -60.0, 80.0, 20.0, 0.0, 0.0, 0.0;
  return x0;
}

// One benchmark case: the sequence of initial states and, for warm modes, the warm-start guess
// of each problem (built once, outside the timing).
struct Sequence {
  OcpQp<6, 3> problem;
  std::vector<Vec6> x0;
  std::vector<double> t0;                  // start time of each problem [s] (keep-out timing)
  std::vector<OcpQpSolution<6, 3>> guess;  // empty: cold starts
};

constexpr int kProblems = 200;
// The receding sequence stops before the chaser reaches the cone apex (about step 155), where
// the noisy x0 can leave no feasible first stage for the hard cone rows.
constexpr int kRecedingSteps = 150;

Sequence MakeSamples(int N, bool warm) {
  Sequence s;
  s.problem = MakeReferenceDockingQp(N, 2.0, Center());
  std::mt19937 rng(2024);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < kProblems; ++i) {
    Vec6 x = Center();
    for (int j = 0; j < 3; ++j) {
      x(j) += 0.1 * normal(rng);
      x(3 + j) += 0.001 * normal(rng);
    }
    s.x0.push_back(x);
    s.t0.push_back(0.0);
  }
  if (warm) {
    // Chain: problem i starts from the solution of problem i - 1 (the last one for i = 0).
    RiccatiIpmSolver<6, 3> solver;
    solver.Setup(s.problem, IpmSettings());
    std::vector<OcpQpSolution<6, 3>> solutions;
    for (int i = 0; i < kProblems; ++i) {
      s.problem.x0 = s.x0[i];
      solver.UpdateVectors(s.problem);
      solver.Solve();
      solutions.push_back(solver.solution());
    }
    for (int i = 0; i < kProblems; ++i) s.guess.push_back(solutions[(i + kProblems - 1) % kProblems]);
  }
  return s;
}

Sequence MakeReceding(int N, bool warm) {
  Sequence s;
  s.problem = MakeReferenceDockingQp(N, 2.0, Center());
  RiccatiIpmSolver<6, 3> solver;
  solver.Setup(s.problem, IpmSettings());
  solver.Solve();
  OcpQpSolution<6, 3> previous = solver.solution(), shifted;
  std::mt19937 rng(2025);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < kRecedingSteps; ++i) {
    Vec6 x = previous.x[1];
    for (int j = 0; j < 3; ++j) {
      x(j) += 0.05 * normal(rng);
      x(3 + j) += 0.002 * normal(rng);
    }
    s.x0.push_back(x);
    s.t0.push_back(2.0 * (i + 1));
    ShiftSolution(previous, &shifted);
    if (warm) s.guess.push_back(shifted);
    s.problem.x0 = x;
    SetReferenceKeepOut(s.t0.back(), 2.0, &s.problem);
    solver.UpdateVectors(s.problem);
    solver.WarmStart(shifted);
    solver.Solve();
    previous = solver.solution();
  }
  s.problem.x0 = Center();
  SetReferenceKeepOut(0.0, 2.0, &s.problem);
  return s;
}

void Run(benchmark::State& state, const Sequence& seq) {
  RiccatiIpmSolver<6, 3> solver;
  OcpQp<6, 3> problem = seq.problem;
  if (solver.Setup(problem, IpmSettings()).status != QpStatus::kSolved) {
    state.SkipWithError("Setup failed");
    return;
  }
  std::vector<double> times_ms;
  std::vector<int> iterations;
  long solved = 0, solves = 0, allocations = 0;
  size_t i = 0;
  for (auto _ : state) {
    problem.x0 = seq.x0[i];
    SetReferenceKeepOut(seq.t0[i], 2.0, &problem);
    g_allocations = 0;
    g_count = true;
    const auto start = std::chrono::steady_clock::now();
    solver.UpdateVectors(problem);
    if (!seq.guess.empty()) solver.WarmStart(seq.guess[i]);
    const QpResult result = solver.Solve();
    const auto stop = std::chrono::steady_clock::now();
    g_count = false;
    allocations += g_allocations.load();
    benchmark::DoNotOptimize(solver.solution().u[0].data());
    times_ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
    iterations.push_back(result.iterations);
    solved += result.status == QpStatus::kSolved ? 1 : 0;
    ++solves;
    i = (i + 1) % seq.x0.size();
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
  };
  std::vector<double> its(iterations.begin(), iterations.end());
  double mean_its = 0.0;
  for (double v : its) mean_its += v;
  state.counters["median_ms"] = quantile(times_ms, 0.5);
  state.counters["p95_ms"] = quantile(times_ms, 0.95);
  state.counters["iter_mean"] = mean_its / its.size();
  state.counters["iter_median"] = quantile(its, 0.5);
  state.counters["solved"] = static_cast<double>(solved) / solves;
  state.counters["allocs"] = static_cast<double>(allocations) / solves;
}

void BM_Cold(benchmark::State& state) {
  static Sequence seq50 = MakeSamples(50, false), seq100 = MakeSamples(100, false);
  Run(state, state.range(0) == 50 ? seq50 : seq100);
}
void BM_WarmSamples(benchmark::State& state) {
  static Sequence seq50 = MakeSamples(50, true), seq100 = MakeSamples(100, true);
  Run(state, state.range(0) == 50 ? seq50 : seq100);
}
void BM_ColdReceding(benchmark::State& state) {
  static Sequence seq50 = MakeReceding(50, false), seq100 = MakeReceding(100, false);
  Run(state, state.range(0) == 50 ? seq50 : seq100);
}
void BM_WarmReceding(benchmark::State& state) {
  static Sequence seq50 = MakeReceding(50, true), seq100 = MakeReceding(100, true);
  Run(state, state.range(0) == 50 ? seq50 : seq100);
}

BENCHMARK(BM_Cold)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarmSamples)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ColdReceding)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarmReceding)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sloshdock::mpc

BENCHMARK_MAIN();
