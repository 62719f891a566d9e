// Generalised advantage estimation (paper eq. 9) against a hand-worked example and the two
// closed forms lambda = 0 (one-step TD error) and lambda = 1 (discounted Monte Carlo return
// minus the value), and the bootstrap rule of Gymnasium's end semantics.
#include "sloshdock/rl/buffers/gae.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sloshdock/common/rng.h"

namespace sloshdock::rl {
namespace {

// The outputs are stored as float: values of order 1-10 carry a rounding error of about
// 1e-6, so 1e-5 separates rounding from a wrong formula (the smallest hand-worked term that a
// wrong recursion would change is 0.36).
constexpr double kFloatTolerance = 1e-5;

TEST(GaeTest, MatchesHandWorkedExampleWithEpisodeEndInTheMiddle) {
  // T = 3 steps, N = 2 copies, time-major index t * 2 + n; gamma 0.9, lambda 0.8
  // (gamma * lambda = 0.72).
  //
  // Copy 0: r = [1, 0.5, -1], V = [0.5, 1, 2], no end, V(last) = 4.
  //   delta_2 = -1 + 0.9 * 4 - 2   = 0.6    A_2 = 0.6                     R_2 = 2.6
  //   delta_1 = 0.5 + 0.9 * 2 - 1  = 1.3    A_1 = 1.3 + 0.72 * 0.6 = 1.732  R_1 = 2.732
  //   delta_0 = 1 + 0.9 * 1 - 0.5  = 1.4    A_0 = 1.4 + 0.72 * 1.732
  //                                             = 2.64704                 R_0 = 3.14704
  // Copy 1: r = [2, 1, 0.5], V = [1, 0.5, -1], episode ended at t = 1, V(last) = 3.
  //   delta_2 = 0.5 + 0.9 * 3 + 1  = 4.2    A_2 = 4.2                     R_2 = 3.2
  //   delta_1 = 1 - 0.5 (ended)    = 0.5    A_1 = 0.5 (nothing flows back) R_1 = 1.0
  //   delta_0 = 2 + 0.9 * 0.5 - 1  = 1.45   A_0 = 1.45 + 0.72 * 0.5 = 1.81  R_0 = 2.81
  const std::vector<float> rewards = {1.0f, 2.0f, 0.5f, 1.0f, -1.0f, 0.5f};
  const std::vector<float> values = {0.5f, 1.0f, 1.0f, 0.5f, 2.0f, -1.0f};
  const std::vector<std::uint8_t> ended = {0, 0, 0, 1, 0, 0};
  const std::vector<float> last_values = {4.0f, 3.0f};
  std::vector<float> advantages(6), returns(6);
  ComputeGae(3, 2, rewards.data(), values.data(), ended.data(), last_values.data(), 0.9, 0.8,
             advantages.data(), returns.data());

  const std::vector<double> expected_advantages = {2.64704, 1.81, 1.732, 0.5, 0.6, 4.2};
  const std::vector<double> expected_returns = {3.14704, 2.81, 2.732, 1.0, 2.6, 3.2};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(advantages[i], expected_advantages[i], kFloatTolerance) << "index " << i;
    EXPECT_NEAR(returns[i], expected_returns[i], kFloatTolerance) << "index " << i;
  }
}

TEST(GaeTest, EndAtTheLastStepIgnoresTheLastValue) {
  // One copy, two steps, the episode ends at the last step: V(last) belongs to the next
  // episode and must not enter. delta_1 = 1 - 2 = -1; A_0 = (3 + 0.5 * 2 - 1) + 0.5 * 1 * (-1)
  // = 2.5 with gamma 0.5, lambda 1.
  const std::vector<float> rewards = {3.0f, 1.0f};
  const std::vector<float> values = {1.0f, 2.0f};
  const std::vector<std::uint8_t> ended = {0, 1};
  for (float last : {0.0f, 100.0f, -7.0f}) {
    std::vector<float> advantages(2), returns(2);
    ComputeGae(2, 1, rewards.data(), values.data(), ended.data(), &last, 0.5, 1.0,
               advantages.data(), returns.data());
    EXPECT_NEAR(advantages[1], -1.0, kFloatTolerance);
    EXPECT_NEAR(advantages[0], 2.5, kFloatTolerance);
  }
}

// Random rollout data for the closed-form checks.
struct Rollout {
  int steps = 0;
  int envs = 0;
  std::vector<float> rewards, values, last_values;
  std::vector<std::uint8_t> ended;
};

Rollout RandomRollout(int steps, int envs, double end_probability, std::uint64_t seed) {
  Rng rng(seed);
  Rollout r;
  r.steps = steps;
  r.envs = envs;
  for (int i = 0; i < steps * envs; ++i) {
    r.rewards.push_back(static_cast<float>(rng.Uniform(-2.0, 2.0)));
    r.values.push_back(static_cast<float>(rng.Uniform(-3.0, 3.0)));
    r.ended.push_back(rng.Uniform() < end_probability ? 1 : 0);
  }
  for (int n = 0; n < envs; ++n) r.last_values.push_back(static_cast<float>(rng.Uniform(-3, 3)));
  return r;
}

TEST(GaeTest, LambdaZeroIsTheOneStepTdError) {
  const Rollout r = RandomRollout(17, 3, 0.2, 11);
  const double gamma = 0.95;
  std::vector<float> advantages(r.rewards.size()), returns(r.rewards.size());
  ComputeGae(r.steps, r.envs, r.rewards.data(), r.values.data(), r.ended.data(),
             r.last_values.data(), gamma, 0.0, advantages.data(), returns.data());
  for (int t = 0; t < r.steps; ++t) {
    for (int n = 0; n < r.envs; ++n) {
      const int i = t * r.envs + n;
      const double next_value = t + 1 < r.steps ? r.values[i + r.envs] : r.last_values[n];
      const double delta = r.rewards[i] + (r.ended[i] ? 0.0 : gamma * next_value) - r.values[i];
      EXPECT_NEAR(advantages[i], delta, kFloatTolerance) << "t " << t << " n " << n;
      EXPECT_NEAR(returns[i], delta + r.values[i], kFloatTolerance) << "t " << t << " n " << n;
    }
  }
}

TEST(GaeTest, LambdaOneWithoutEndsIsTheDiscountedReturnMinusTheValue) {
  const Rollout r = RandomRollout(20, 3, 0.0, 12);
  const double gamma = 0.9;
  std::vector<float> advantages(r.rewards.size()), returns(r.rewards.size());
  ComputeGae(r.steps, r.envs, r.rewards.data(), r.values.data(), r.ended.data(),
             r.last_values.data(), gamma, 1.0, advantages.data(), returns.data());
  for (int t = 0; t < r.steps; ++t) {
    for (int n = 0; n < r.envs; ++n) {
      // G_t = sum_{k >= t} gamma^(k - t) r_k + gamma^(T - t) V(last).
      double g = 0.0;
      for (int k = t; k < r.steps; ++k) g += std::pow(gamma, k - t) * r.rewards[k * r.envs + n];
      g += std::pow(gamma, r.steps - t) * r.last_values[n];
      const int i = t * r.envs + n;
      EXPECT_NEAR(advantages[i], g - r.values[i], kFloatTolerance) << "t " << t << " n " << n;
      EXPECT_NEAR(returns[i], g, kFloatTolerance) << "t " << t << " n " << n;
    }
  }
}

TEST(BootstrapTest, TerminatedCutsTheNextValueAndOtherwiseKeepsIt) {
  // r + gamma V(next): 1 + 0.9 * 5 = 5.5 when the episode goes on or was cut by the time limit.
  EXPECT_DOUBLE_EQ(BootstrapTarget(1.0, 5.0, /*terminated=*/false, 0.9), 5.5);
  EXPECT_DOUBLE_EQ(BootstrapTarget(1.0, 5.0, /*terminated=*/true, 0.9), 1.0);
  EXPECT_DOUBLE_EQ(BootstrapTarget(-2.0, 4.0, false, 0.0), -2.0);
}

TEST(BootstrapTest, TruncationAddsGammaTimesTheFinalValueOnlyWhenNotTerminated) {
  // Truncated only: -1 + 0.9 * 10 = 8.
  EXPECT_DOUBLE_EQ(AddTruncationBootstrap(-1.0, 10.0, false, true, 0.9), 8.0);
  // Terminated (with or without the time limit at the same step): the future is worth zero.
  EXPECT_DOUBLE_EQ(AddTruncationBootstrap(-1.0, 10.0, true, true, 0.9), -1.0);
  EXPECT_DOUBLE_EQ(AddTruncationBootstrap(-1.0, 10.0, true, false, 0.9), -1.0);
  // An ordinary step: unchanged (GAE bootstraps it from the next stored value instead).
  EXPECT_DOUBLE_EQ(AddTruncationBootstrap(-1.0, 10.0, false, false, 0.9), -1.0);
}

TEST(BootstrapTest, TruncatedStepThroughGaeEqualsTheOneStepTarget) {
  // A truncated step stored as ended with the bootstrap in its reward gives the advantage
  // r + gamma V(final) - V, i.e. BootstrapTarget(..., terminated = false) - V.
  const double gamma = 0.9;
  const float reward = static_cast<float>(AddTruncationBootstrap(-1.0, 10.0, false, true, gamma));
  const float value = 2.0f;
  const std::uint8_t ended = 1;
  const float last = 123.0f;  // the next episode's first value: must not enter
  float advantage = 0, ret = 0;
  ComputeGae(1, 1, &reward, &value, &ended, &last, gamma, 0.95, &advantage, &ret);
  EXPECT_NEAR(advantage, BootstrapTarget(-1.0, 10.0, false, gamma) - 2.0, kFloatTolerance);
}

}  // namespace
}  // namespace sloshdock::rl
