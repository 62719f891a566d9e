// The vectorised env: results independent of the thread count, copy i equal to a standalone
// task seeded with DeriveSeed(seed, i), same-step autoreset, episode statistics, errors raised
// on worker threads, exact save/restore, and no allocation inside Step().
#include "sloshdock/tasks/vector_env.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "allocation_counter.h"
#include "sloshdock/tasks/pendulum_task.h"

// Counts every operator new while g_count_allocations is set (for the no-allocation test).
// The replacements are kept out of line so that the compiler does not pair an inlined free()
// with a new-expression and warn about a mismatch.
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

__attribute__((noinline)) void* operator new(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace sloshdock::tasks::testing {
void StartCountingAllocations() {
  g_allocations = 0;
  g_count_allocations = true;
}
long StopCountingAllocations() {
  g_count_allocations = false;
  return g_allocations.load();
}
}  // namespace sloshdock::tasks::testing

namespace sloshdock::tasks {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Pseudo-random torques in [-2.5, 2.5] (some beyond the limit, so clipping is exercised).
RowMatrix RandomActions(Rng& rng, int num_envs) {
  RowMatrix actions(num_envs, 1);
  for (int i = 0; i < num_envs; ++i) actions(i, 0) = rng.Uniform(-2.5, 2.5);
  return actions;
}

// Everything a run of the env produces, step by step.
struct Trace {
  std::vector<RowMatrix> observations;
  std::vector<Eigen::VectorXd> rewards;
  std::vector<RowMatrix> infos;
  std::vector<EpisodeRecord> episodes;
};

Trace RunSteps(VectorEnv& env, int steps, std::uint64_t action_seed) {
  Trace trace;
  Rng rng(action_seed);
  for (int step = 0; step < steps; ++step) {
    env.Step(RandomActions(rng, env.num_envs()));
    trace.observations.push_back(env.observations());
    trace.rewards.push_back(env.rewards());
    trace.infos.push_back(env.infos());
    for (const EpisodeRecord& e : env.finished_episodes()) trace.episodes.push_back(e);
  }
  return trace;
}

void ExpectSameEpisodes(const std::vector<EpisodeRecord>& a, const std::vector<EpisodeRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].env_index, b[k].env_index);
    EXPECT_EQ(a[k].episode_return, b[k].episode_return);
    EXPECT_EQ(a[k].length, b[k].length);
    EXPECT_EQ(a[k].terminated, b[k].terminated);
  }
}

void ExpectSameTrace(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t s = 0; s < a.observations.size(); ++s) {
    ASSERT_EQ(a.observations[s], b.observations[s]) << "step " << s;
    ASSERT_EQ(a.rewards[s], b.rewards[s]) << "step " << s;
    ASSERT_EQ(a.infos[s], b.infos[s]) << "step " << s;
  }
  ExpectSameEpisodes(a.episodes, b.episodes);
}

// A pendulum that throws from Step() when the torque exceeds 100 (which VectorEnv's own checks
// let through), to raise an exception inside a worker thread.
class ThrowingTask : public Task {
 public:
  std::string name() const override { return "throwing"; }
  const BoxSpace& observation_space() const override { return inner_.observation_space(); }
  const BoxSpace& action_space() const override { return inner_.action_space(); }
  const std::vector<std::string>& info_names() const override { return inner_.info_names(); }
  int max_episode_steps() const override { return inner_.max_episode_steps(); }
  void Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> obs) override {
    inner_.Reset(seed, obs);
  }
  StepOutcome Step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> obs,
                   Eigen::Ref<Eigen::VectorXd> info) override {
    if (action[0] > 100.0) throw InputError("torque too large");
    return inner_.Step(action, obs, info);
  }
  std::string SaveState() const override { return inner_.SaveState(); }
  void LoadState(const std::string& state) override { inner_.LoadState(state); }
  std::unique_ptr<Task> Clone() const override { return std::make_unique<ThrowingTask>(*this); }

 private:
  PendulumTask inner_;
};

TEST(DeriveSeed, IsTheSplitMix64Stream) {
  // The first outputs of SplitMix64 seeded with 0, as published with the reference code.
  EXPECT_EQ(DeriveSeed(0, 0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(DeriveSeed(0, 1), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(DeriveSeed(0, 2), 0x06C45D188009454FULL);
  EXPECT_NE(DeriveSeed(1, 0), DeriveSeed(0, 0));
}

TEST(VectorEnv, ConstructorRejectsBadCounts) {
  const PendulumTask prototype;
  EXPECT_THAT([&] { VectorEnv env(prototype, 0, 1, 1); },
              ThrowsMessage<InputError>(HasSubstr("num_envs' = 0")));
  EXPECT_THAT([&] { VectorEnv env(prototype, 4, 0, 1); },
              ThrowsMessage<InputError>(HasSubstr("num_threads' = 0")));
  VectorEnv env(prototype, 5, 8, 1);  // more threads than copies is allowed
  EXPECT_EQ(env.num_envs(), 5);
  EXPECT_EQ(env.observation_dim(), 3);
  EXPECT_EQ(env.action_dim(), 1);
  EXPECT_EQ(env.infos().cols(), 3);
}

TEST(VectorEnv, ResultsAreBitIdenticalForAnyThreadCount) {
  const PendulumTask prototype;
  std::vector<Trace> traces;
  for (int threads : {1, 2, 3, 8}) {
    VectorEnv env(prototype, 8, threads, 2024);
    env.Reset();
    traces.push_back(RunSteps(env, 1000, 77));
    EXPECT_EQ(env.total_steps(), 8000);
  }
  // 8 copies x 5 complete episodes of 200 steps.
  EXPECT_EQ(traces[0].episodes.size(), 40u);
  for (std::size_t k = 1; k < traces.size(); ++k) ExpectSameTrace(traces[0], traces[k]);
}

TEST(VectorEnv, CopyIBehavesAsAStandaloneTaskWithTheDerivedSeed) {
  const PendulumTask prototype;
  const std::uint64_t seed = 31;
  const int num_envs = 4;
  VectorEnv env(prototype, num_envs, 2, seed);
  env.Reset();

  // Standalone copies reset with the derived seeds give the same first observations.
  std::vector<PendulumTask> reference(num_envs);
  std::vector<Eigen::VectorXd> ref_obs(num_envs, Eigen::VectorXd(3));
  std::vector<double> ref_returns(num_envs, 0.0);
  for (int i = 0; i < num_envs; ++i) {
    reference[i].Reset(DeriveSeed(seed, i), ref_obs[i]);
    EXPECT_EQ(env.observations().row(i).transpose(), ref_obs[i]);
  }

  Rng rng(5);
  Eigen::VectorXd info(3);
  for (int step = 1; step <= 450; ++step) {
    const RowMatrix actions = RandomActions(rng, num_envs);
    env.Step(actions);
    const bool episode_end = step % 200 == 0;
    ASSERT_EQ(env.finished_episodes().size(),
              episode_end ? static_cast<std::size_t>(num_envs) : 0u);
    for (int i = 0; i < num_envs; ++i) {
      const StepOutcome outcome = reference[i].Step(actions.row(i).transpose(), ref_obs[i], info);
      ref_returns[i] += outcome.reward;
      ASSERT_EQ(env.rewards()[i], outcome.reward) << "step " << step << " copy " << i;
      ASSERT_EQ(env.infos().row(i).transpose(), info);
      ASSERT_FALSE(env.terminated()[i]);
      ASSERT_EQ(env.truncated()[i] != 0, episode_end) << "step " << step;
      if (!episode_end) {
        ASSERT_EQ(env.observations().row(i).transpose(), ref_obs[i]);
        continue;
      }
      // Autoreset: the final observation is the standalone task's step-200 observation, the
      // current one is the first of a fresh episode (the standalone's next unseeded reset).
      EXPECT_EQ(env.final_observations().row(i).transpose(), ref_obs[i]);
      const EpisodeRecord& record = env.finished_episodes()[i];
      EXPECT_EQ(record.env_index, i);
      EXPECT_EQ(record.length, 200);
      EXPECT_FALSE(record.terminated);
      EXPECT_NEAR(record.episode_return, ref_returns[i], 1e-9 * std::abs(ref_returns[i]));
      ref_returns[i] = 0.0;
      reference[i].Reset(std::nullopt, ref_obs[i]);
      EXPECT_EQ(env.observations().row(i).transpose(), ref_obs[i]);
      EXPECT_NE(env.observations().row(i), env.final_observations().row(i));
      EXPECT_EQ(env.task(i).SaveState(), reference[i].SaveState());
    }
  }
}

TEST(VectorEnv, EpisodeReturnIsTheSumOfTheRewards) {
  const PendulumTask prototype;
  VectorEnv env(prototype, 3, 1, 8);
  env.Reset();
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(3);
  Rng rng(1);
  for (int step = 1; step <= 200; ++step) {
    env.Step(RandomActions(rng, 3));
    sums += env.rewards();
  }
  ASSERT_EQ(env.finished_episodes().size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(env.finished_episodes()[i].env_index, i);
    EXPECT_NEAR(env.finished_episodes()[i].episode_return, sums[i], 1e-9 * std::abs(sums[i]));
    EXPECT_LT(env.finished_episodes()[i].episode_return, 0.0);
  }
  // The statistics restart with the next episode.
  env.Step(RandomActions(rng, 3));
  EXPECT_TRUE(env.finished_episodes().empty());
}

TEST(VectorEnv, ResetClearsTheEpisodeStatistics) {
  const PendulumTask prototype;
  VectorEnv env(prototype, 2, 2, 3);
  env.Reset();
  const RowMatrix first = env.observations();
  Rng rng(2);
  for (int step = 0; step < 50; ++step) env.Step(RandomActions(rng, 2));

  // After a mid-episode Reset() the next episode is a full 200 steps from there.
  const RowMatrix before = env.observations();
  env.Reset();
  EXPECT_NE(env.observations(), before);
  EXPECT_NE(env.observations(), first);  // continued streams, not a re-seed
  for (int step = 1; step <= 200; ++step) {
    env.Step(RandomActions(rng, 2));
    ASSERT_EQ(env.finished_episodes().size(), step == 200 ? 2u : 0u) << "step " << step;
  }
  EXPECT_EQ(env.finished_episodes()[0].length, 200);
  EXPECT_EQ(env.finished_episodes()[1].length, 200);
}

TEST(VectorEnv, NanActionThrowsNamingTheRowAndLeavesTheEnvUsable) {
  const PendulumTask prototype;
  for (int threads : {1, 2}) {
    VectorEnv env(prototype, 4, threads, 9);
    VectorEnv twin(prototype, 4, threads, 9);
    env.Reset();
    twin.Reset();
    Rng rng(3);
    RowMatrix actions = RandomActions(rng, 4);
    env.Step(actions);
    twin.Step(actions);

    // Row 3 is stepped by the worker thread when threads = 2; nothing may change.
    const RowMatrix before = env.observations();
    RowMatrix bad = RandomActions(rng, 4);
    bad(3, 0) = std::nan("");
    EXPECT_THAT([&] { env.Step(bad); },
                ThrowsMessage<InputError>(HasSubstr("actions row 3 column 0 is NaN")));
    EXPECT_EQ(env.observations(), before);
    EXPECT_EQ(env.total_steps(), 4);

    // The env carries on exactly as one that never saw the NaN.
    for (int step = 0; step < 250; ++step) {
      actions = RandomActions(rng, 4);
      env.Step(actions);
      twin.Step(actions);
      ASSERT_EQ(env.observations(), twin.observations());
    }
    EXPECT_EQ(env.SaveState(), twin.SaveState());
  }
}

TEST(VectorEnv, TaskExceptionOnAWorkerThreadReachesTheCaller) {
  const ThrowingTask prototype;
  VectorEnv env(prototype, 4, 2, 6);  // blocks: copies {0, 1} here, {2, 3} on the worker
  env.Reset();
  Rng rng(4);
  for (int bad_row : {3, 0}) {
    RowMatrix actions = RandomActions(rng, 4);
    actions(bad_row, 0) = 1000.0;
    EXPECT_THAT([&] { env.Step(actions); }, ThrowsMessage<InputError>("torque too large"))
        << "row " << bad_row;
  }
  // Both blocks failing at once: still one exception, and the pool keeps working.
  RowMatrix actions = RandomActions(rng, 4);
  actions(0, 0) = actions(2, 0) = 1000.0;
  EXPECT_THROW(env.Step(actions), InputError);
  for (int step = 0; step < 300; ++step) {
    env.Step(RandomActions(rng, 4));
    ASSERT_TRUE(env.observations().allFinite());
  }
}

TEST(VectorEnv, WrongActionShapeThrows) {
  const PendulumTask prototype;
  VectorEnv env(prototype, 3, 2, 1);
  env.Reset();
  EXPECT_THAT(
      [&] { env.Step(RowMatrix::Zero(2, 1)); },
      ThrowsMessage<InputError>(HasSubstr("shape 2 x 1; expected num_envs x action_dim = 3 x 1")));
  EXPECT_THROW(env.Step(RowMatrix::Zero(3, 2)), InputError);
  EXPECT_THROW(env.Step(RowMatrix::Zero(3, 0)), InputError);
  EXPECT_NO_THROW(env.Step(RowMatrix::Zero(3, 1)));
}

TEST(VectorEnv, SaveAndLoadContinueBitIdentically) {
  const PendulumTask prototype;
  VectorEnv original(prototype, 5, 3, 100);
  original.Reset();
  Rng rng(6);
  for (int step = 0; step < 150; ++step) original.Step(RandomActions(rng, 5));
  const std::string state = original.SaveState();

  // A different seed and thread count: everything comes from the state string.
  VectorEnv restored(prototype, 5, 1, 555);
  restored.LoadState(state);
  EXPECT_EQ(restored.observations(), original.observations());
  EXPECT_EQ(restored.total_steps(), original.total_steps());
  const Trace a = RunSteps(original, 300, 12);  // crosses the autoresets at steps 200 and 400
  const Trace b = RunSteps(restored, 300, 12);
  ExpectSameTrace(a, b);
  EXPECT_EQ(a.episodes.size(), 10u);
  EXPECT_EQ(a.episodes[0].length, 200);  // running lengths were restored too
  EXPECT_EQ(original.SaveState(), restored.SaveState());

  // The seeded flag is restored: a later Reset() continues the streams in both.
  original.Reset();
  restored.Reset();
  EXPECT_EQ(original.observations(), restored.observations());
}

TEST(VectorEnv, LoadStateRejectsMismatchesAndCorruption) {
  const PendulumTask prototype;
  VectorEnv source(prototype, 4, 1, 1);
  source.Reset();
  source.Step(RowMatrix::Zero(4, 1));
  const std::string state = source.SaveState();

  VectorEnv other_size(prototype, 3, 1, 1);
  EXPECT_THAT([&] { other_size.LoadState(state); },
              ThrowsMessage<InputError>(HasSubstr("it has 4 copies, this env has 3")));

  // Truncated, extended, mangled, foreign: each throws and leaves the env unchanged.
  VectorEnv target(prototype, 4, 2, 2);
  target.Reset();
  const std::string target_state = target.SaveState();
  std::string mangled = state;
  const std::size_t copy_tag = state.find("pendulum-v1-state");
  ASSERT_NE(copy_tag, std::string::npos);
  mangled[copy_tag + 3] = 'X';  // inside the first copy's own tag
  for (const std::string& bad : {std::string(), std::string("nonsense"), state.substr(0, 100),
                                 state.substr(0, state.size() - 1), state + "x", mangled}) {
    EXPECT_THROW(target.LoadState(bad), InputError);
    EXPECT_EQ(target.SaveState(), target_state);
  }
  EXPECT_NO_THROW(target.LoadState(state));
  EXPECT_EQ(target.SaveState(), state);
}

TEST(VectorEnv, StepDoesNotAllocateInTheSteadyState) {
  const PendulumTask prototype;
  for (int threads : {1, 3}) {
    VectorEnv env(prototype, 6, threads, 4);
    env.Reset();
    Rng rng(8);
    const RowMatrix actions = RandomActions(rng, 6);
    env.Step(actions);

    // 400 steps include two autoresets of every copy.
    g_allocations = 0;
    g_count_allocations = true;
    for (int step = 0; step < 400; ++step) env.Step(actions);
    g_count_allocations = false;
    EXPECT_EQ(g_allocations.load(), 0) << threads << " threads";
  }
}

TEST(VectorEnvDeathTest, StepBeforeResetIsABug) {
  const PendulumTask prototype;
  VectorEnv env(prototype, 2, 1, 1);
  EXPECT_DEATH(env.Step(RowMatrix::Zero(2, 1)), "called before Reset");
}

}  // namespace
}  // namespace sloshdock::tasks
