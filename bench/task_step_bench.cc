// Environment steps per second of every learning task, single thread, with the MPC re-plan cost
// shown on its own, and the heap allocations per step (0 expected).
//
//   build/bench/task_step_bench                      all tasks
//   build/bench/task_step_bench --benchmark_filter=Docking
//
// Each step uses a fixed pseudo-random action; when an episode ends the task is reset (outside
// the timed region). Pendulum-v1 is the baseline in the same process.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/planar/planar_platform.h"
#include "sloshdock/mpc/docking/mpc_planner.h"
#include "sloshdock/mpc/planar/planar_mpc.h"
#include "sloshdock/tasks/docking_task.h"
#include "sloshdock/tasks/task_registry.h"
#include "sloshdock/tasks/vector_env.h"

static std::atomic<long> g_allocations{0};

// Out of line, so that the compiler does not pair an inlined free() with a new-expression.
__attribute__((noinline)) void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace sloshdock;

// Steps a task with actions in [-0.5, 0.5]; resets (untimed) at the end of an episode.
void TaskSteps(benchmark::State& bench, const char* name) {
  const std::unique_ptr<tasks::Task> task = tasks::MakeTask(name);
  const int obs_dim = task->observation_space().dim();
  const int act_dim = task->action_space().dim();
  Eigen::VectorXd obs(obs_dim), info(task->info_names().size());
  Eigen::VectorXd action(act_dim);
  const Eigen::VectorXd low = task->action_space().low, high = task->action_space().high;
  Rng rng(1);
  std::uint64_t episode = 0;
  task->Reset(episode, obs);
  long allocations = 0, steps = 0;
  for (auto _ : bench) {
    for (int i = 0; i < act_dim; ++i) {
      action[i] = 0.5 * (low[i] + high[i]) + 0.25 * (high[i] - low[i]) * rng.Uniform(-1.0, 1.0);
    }
    const long before = g_allocations.load();
    const tasks::StepOutcome o = task->Step(action, obs, info);
    allocations += g_allocations.load() - before;
    ++steps;
    if (o.terminated || o.truncated) {
      bench.PauseTiming();
      task->Reset(++episode, obs);
      bench.ResumeTiming();
    }
  }
  bench.counters["env_steps_per_s"] = benchmark::Counter(static_cast<double>(steps),
                                                         benchmark::Counter::kIsRate);
  bench.counters["allocations_per_step"] =
      benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
  bench.counters["episodes"] = static_cast<double>(episode);
}

void BM_PendulumBaseline(benchmark::State& bench) { TaskSteps(bench, "pendulum"); }
void BM_DockingStep(benchmark::State& bench) { TaskSteps(bench, "docking"); }
void BM_DockingMpcStep(benchmark::State& bench) { TaskSteps(bench, "docking_mpc"); }
void BM_DockingResidualStep(benchmark::State& bench) { TaskSteps(bench, "docking_residual"); }
void BM_PlanarLabStep(benchmark::State& bench) { TaskSteps(bench, "planar_lab"); }
void BM_PlanarLabMpcStep(benchmark::State& bench) { TaskSteps(bench, "planar_lab_mpc"); }
BENCHMARK(BM_PendulumBaseline);
BENCHMARK(BM_DockingStep);
BENCHMARK(BM_DockingMpcStep);
BENCHMARK(BM_DockingResidualStep);
BENCHMARK(BM_PlanarLabStep);
BENCHMARK(BM_PlanarLabMpcStep);

// Eight copies of a task in the vector env (tasks/vector_env.h) on range(0) worker threads, with
// autoreset inside the timed step (as a vector env runs): the C++ side of the Python VectorEnv
// benchmark (bench/python_env_bench.py). env_steps_per_s counts the copies' steps.
void VectorSteps(benchmark::State& bench, const char* name) {
  constexpr int kCopies = 8;
  const std::unique_ptr<tasks::Task> task = tasks::MakeTask(name);
  tasks::VectorEnv env(*task, kCopies, static_cast<int>(bench.range(0)), 1);
  const int act_dim = task->action_space().dim();
  const Eigen::VectorXd low = task->action_space().low, high = task->action_space().high;
  tasks::RowMatrix actions(kCopies, act_dim);
  Rng rng(1);
  env.Reset();
  long steps = 0;
  for (auto _ : bench) {
    for (int e = 0; e < kCopies; ++e) {
      for (int i = 0; i < act_dim; ++i) {
        actions(e, i) = 0.5 * (low[i] + high[i]) + 0.25 * (high[i] - low[i]) * rng.Uniform(-1.0, 1.0);
      }
    }
    env.Step(actions);
    steps += kCopies;
  }
  bench.counters["env_steps_per_s"] = benchmark::Counter(static_cast<double>(steps),
                                                         benchmark::Counter::kIsRate);
}
void BM_VectorDocking8(benchmark::State& bench) { VectorSteps(bench, "docking"); }
void BM_VectorPlanarLab8(benchmark::State& bench) { VectorSteps(bench, "planar_lab"); }
// One thread: the main thread's CPU time, as the single-task benchmarks above; two: wall time.
BENCHMARK(BM_VectorDocking8)->Arg(1);
BENCHMARK(BM_VectorDocking8)->Arg(2)->UseRealTime();
BENCHMARK(BM_VectorPlanarLab8)->Arg(1);
BENCHMARK(BM_VectorPlanarLab8)->Arg(2)->UseRealTime();

// One warm-started docking re-plan (the MPC part of a docking_mpc step every replan_period),
// along a closed-loop approach so that each plan is a realistic receding-horizon solve.
void BM_DockingReplan(benchmark::State& bench) {
  const tasks::DockingTaskSpec spec;
  dynamics::TankerSpec vehicle = spec.tanker;
  vehicle.slosh.fill = 0.5;
  const dynamics::TankerModel model = dynamics::BuildTankerModel(vehicle);
  auto make = [&] {
    return std::make_unique<mpc::MpcPlanner>(spec.mpc, spec.scenario, model.total_mass,
                                             model.orbit.mean_motion);
  };
  std::unique_ptr<mpc::MpcPlanner> planner = make();
  mpc::Vector6 s;
  s << 30.0, -80.0, 5.0, 0.0, 0.0, 0.0;
  double t = 0.0;
  planner->Plan(t, s);
  long iterations = 0;
  for (auto _ : bench) {
    // Move along the plan, then re-plan from there.
    mpc::Vector6 next, unused;
    planner->Reference(t + spec.mpc.replan_period, &next, &unused);
    t += spec.mpc.replan_period;
    const long before = planner->stats().total_iterations;
    planner->Plan(t, next);
    iterations += planner->stats().total_iterations - before;
    if (t > 2000.0) {
      bench.PauseTiming();
      planner = make();
      t = 0.0;
      planner->Plan(t, s);
      bench.ResumeTiming();
    }
  }
  bench.counters["qp_iterations_per_plan"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DockingReplan);

// One planar re-plan from a state on a recovering trajectory.
void BM_PlanarReplan(benchmark::State& bench) {
  const dynamics::PlanarPlatformModel platform{dynamics::PlanarPlatformSpec()};
  mpc::PlanarMpcPlanner planner(mpc::PlanarMpcSpec(), platform);
  dynamics::PlanarVector x;
  x << 0.8, -0.5, 0.6, 0.1, 0.0, 0.05;
  double t = 0.0;
  planner.Plan(t, x);
  for (auto _ : bench) {
    dynamics::PlanarVector next, unused;
    planner.Reference(t + 0.1, &next, &unused);
    t += 0.1;
    planner.Plan(t, next);
    if (t > 30.0) {
      bench.PauseTiming();
      planner.Reset();
      t = 0.0;
      planner.Plan(t, x);
      bench.ResumeTiming();
    }
  }
}
BENCHMARK(BM_PlanarReplan);

}  // namespace

BENCHMARK_MAIN();
