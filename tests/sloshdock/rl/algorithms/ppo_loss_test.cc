// PPO's clipped surrogate (paper eq. 7): hand-computed values, the gradient that vanishes
// exactly where clipping is active (checked with autograd), and the KL / clip-fraction
// diagnostics.
#include "sloshdock/rl/algorithms/ppo_loss.h"

#include <gtest/gtest.h>
#include <torch/types.h>

#include <cmath>
#include <vector>

#include "sloshdock/common/rng.h"

namespace sloshdock::rl {
namespace {

torch::Tensor Doubles(const std::vector<double>& v) {
  return torch::tensor(v, torch::dtype(torch::kDouble));
}

// In double precision the loss is a mean of a few exact products: 1e-12 is rounding only.
constexpr double kTight = 1e-12;

TEST(ClippedSurrogateLossTest, HandComputedValuesInsideAndOutsideTheClipRange) {
  const double eps = 0.2;
  // Per element, max(-A r, -A clip(r, 0.8, 1.2)):
  //   A = +2, r = 0.5: max(-1.0, -1.6) = -1.0  (unclipped: a worse action is not protected)
  //   A = +2, r = 0.9: max(-1.8, -1.8) = -1.8  (inside the range)
  //   A = +2, r = 1.5: max(-3.0, -2.4) = -2.4  (clipped: no gain beyond 1 + eps)
  //   A = -1, r = 0.5: max( 0.5,  0.8) =  0.8  (clipped: no gain beyond 1 - eps)
  //   A = -1, r = 1.1: max( 1.1,  1.1) =  1.1  (inside)
  //   A = -1, r = 1.5: max( 1.5,  1.2) =  1.5  (unclipped)
  const std::vector<double> ratios = {0.5, 0.9, 1.5, 0.5, 1.1, 1.5};
  const std::vector<double> advantages = {2, 2, 2, -1, -1, -1};
  const std::vector<double> terms = {-1.0, -1.8, -2.4, 0.8, 1.1, 1.5};
  double mean = 0.0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const double single =
        ClippedSurrogateLoss(Doubles({ratios[i]}), Doubles({advantages[i]}), eps).item<double>();
    EXPECT_NEAR(single, terms[i], kTight) << "element " << i;
    mean += terms[i] / terms.size();
  }
  EXPECT_NEAR(ClippedSurrogateLoss(Doubles(ratios), Doubles(advantages), eps).item<double>(), mean,
              kTight);
}

TEST(ClippedSurrogateLossTest, AtRatioOneItIsMinusTheMeanAdvantage) {
  const torch::Tensor advantages = Doubles({0.3, -1.2, 2.5, 0.0});
  EXPECT_NEAR(ClippedSurrogateLoss(torch::ones({4}, torch::kDouble), advantages, 0.1).item<double>(),
              -advantages.mean().item<double>(), kTight);
}

TEST(ClippedSurrogateLossTest, GradientIsZeroExactlyWhereClippingIsActiveAndMinusAOverNElsewhere) {
  const double eps = 0.2;
  Rng rng(5);
  const int n = 400;
  std::vector<double> r(n), a(n);
  for (int i = 0; i < n; ++i) {
    // Ratios in [0.4, 1.6] away from the kinks at 0.8 and 1.2 (where the gradient jumps).
    do {
      r[i] = rng.Uniform(0.4, 1.6);
    } while (std::abs(r[i] - (1 - eps)) < 1e-3 || std::abs(r[i] - (1 + eps)) < 1e-3);
    a[i] = rng.Uniform(-2.0, 2.0);
  }
  torch::Tensor ratio = Doubles(r).requires_grad_(true);
  ClippedSurrogateLoss(ratio, Doubles(a), eps).backward();
  const torch::Tensor grad = ratio.grad();
  int clipped = 0, free = 0;
  for (int i = 0; i < n; ++i) {
    const bool active = (a[i] > 0 && r[i] > 1 + eps) || (a[i] < 0 && r[i] < 1 - eps);
    const double g = grad[i].item<double>();
    if (active) {
      EXPECT_EQ(g, 0.0) << "r " << r[i] << " A " << a[i];
      ++clipped;
    } else {
      EXPECT_NEAR(g, -a[i] / n, kTight) << "r " << r[i] << " A " << a[i];
      ++free;
    }
  }
  // Both regimes must actually have been exercised (each has probability 1/4 and 3/4).
  EXPECT_GT(clipped, 50);
  EXPECT_GT(free, 200);
}

TEST(ApproximateKlTest, ZeroAtRatioOne) {
  EXPECT_EQ(ApproximateKl(torch::zeros({10})), 0.0);
}

TEST(ApproximateKlTest, IsHalfTheVarianceOfSmallLogRatios) {
  // (e^x - 1 - x) = x^2 / 2 + x^3 / 6 + ...: for a zero-mean log-ratio with |x| <= 0.01 the
  // estimate is 0.5 mean(x^2) = 0.5 var(x) up to a relative 0.01 / 3 from the cubic term, so
  // a relative 1% tolerance separates it from a wrong estimator (e.g. mean(x), or x^2 without
  // the half).
  Rng rng(7);
  const int n = 2000;
  std::vector<double> x(n);
  double mean = 0.0;
  for (double& v : x) {
    v = rng.Uniform(-0.01, 0.01);
    mean += v / n;
  }
  for (double& v : x) v -= mean;
  const torch::Tensor log_ratio = Doubles(x);
  const double variance = log_ratio.var(/*unbiased=*/false).item<double>();
  const double kl = ApproximateKl(log_ratio);
  EXPECT_NEAR(kl, 0.5 * variance, 0.01 * 0.5 * variance);
}

TEST(ApproximateKlTest, IsNonNegativeForLargeLogRatios) {
  // (r - 1) - log r >= 0 for every r > 0, with equality only at r = 1.
  const torch::Tensor log_ratio = Doubles({-3.0, -0.5, 0.7, 2.0});
  EXPECT_GT(ApproximateKl(log_ratio), 0.0);
  // Closed form for one entry: e^2 - 1 - 2.
  EXPECT_NEAR(ApproximateKl(Doubles({2.0})), std::exp(2.0) - 3.0, kTight);
}

TEST(ClipFractionTest, CountsRatiosOutsideTheRange) {
  // Outside [0.8, 1.2]: 0.5, 0.79, 1.21, 2.0, 1.5 -> 5 of 8.
  const torch::Tensor ratio = Doubles({0.5, 0.79, 0.81, 1.0, 1.19, 1.21, 2.0, 1.5});
  EXPECT_DOUBLE_EQ(ClipFraction(ratio, 0.2), 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(ClipFraction(ratio, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(ClipFraction(ratio, 1e-6), 7.0 / 8.0);  // all but r = 1
}

}  // namespace
}  // namespace sloshdock::rl
