// The flat optimiser steps: FlatAdam against torch::optim::Adam on identical gradient
// sequences, ScalarAdam against FlatAdam, the Polyak average and gradient-norm clipping.
#include "sloshdock/rl/nets/flat_optimizer.h"

#include <gtest/gtest.h>
#include <torch/optim/adam.h>
#include <torch/types.h>

#include <cmath>
#include <vector>

#include "sloshdock/common/rng.h"

namespace sloshdock::rl {
namespace {

torch::Tensor RandomTensor(Rng& rng, std::int64_t n, torch::Dtype dtype, double scale = 1.0) {
  torch::Tensor t = torch::empty({n}, torch::kDouble);
  for (std::int64_t i = 0; i < n; ++i) t[i] = scale * rng.Normal();
  return t.to(dtype);
}

// Runs `steps` Adam steps of FlatAdam and of torch::optim::Adam from the same start with the
// same gradient sequence (a different random gradient each step, some with large entries so
// that the adaptive scaling matters) and returns the largest relative difference.
double MaxRelativeDifferenceToTorchAdam(torch::Dtype dtype, int steps, double lr, double beta1,
                                        double beta2, double eps) {
  Rng rng(17);
  const std::int64_t n = 97;
  torch::Tensor flat = RandomTensor(rng, n, dtype);
  torch::Tensor flat_gradients = torch::zeros_like(flat);
  FlatAdam flat_adam(flat, flat_gradients, lr, beta1, beta2, eps);

  torch::Tensor reference = flat.clone().set_requires_grad(true);
  torch::optim::Adam torch_adam({reference},
                                torch::optim::AdamOptions(lr).betas({beta1, beta2}).eps(eps));
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    const torch::Tensor g = RandomTensor(rng, n, dtype, k % 3 == 0 ? 10.0 : 0.1);
    flat_gradients.copy_(g);
    reference.mutable_grad() = g.clone();
    flat_adam.Step();
    torch_adam.step();
    const torch::Tensor diff = (flat - reference.detach()).abs() /
                               reference.detach().abs().clamp_min(1.0);
    worst = std::max(worst, diff.max().item<double>());
  }
  EXPECT_EQ(flat_adam.steps(), steps);
  return worst;
}

TEST(FlatAdamTest, MatchesTorchAdamInDouble) {
  // Same formula in double: only the order of rounding can differ (~1e-16 per step).
  EXPECT_LT(MaxRelativeDifferenceToTorchAdam(torch::kDouble, 30, 1e-2, 0.9, 0.999, 1e-8), 1e-12);
  // PPO's epsilon 1e-5 and other betas.
  EXPECT_LT(MaxRelativeDifferenceToTorchAdam(torch::kDouble, 30, 3e-3, 0.8, 0.99, 1e-5), 1e-12);
}

TEST(FlatAdamTest, MatchesTorchAdamInFloat) {
  // Float rounding (6e-8 relative per operation) accumulated over 30 steps stays below 1e-6.
  EXPECT_LT(MaxRelativeDifferenceToTorchAdam(torch::kFloat, 30, 1e-2, 0.9, 0.999, 1e-8), 1e-6);
}

TEST(FlatAdamTest, FirstStepMovesEachParameterByTheLearningRateAgainstTheGradientSign) {
  // After one step m_hat = g and v_hat = g^2, so the step is lr * g / (|g| + eps).
  torch::Tensor p = torch::tensor({1.0, -2.0, 0.5}, torch::kDouble);
  torch::Tensor g = torch::tensor({3.0, -0.01, 100.0}, torch::kDouble);
  FlatAdam adam(p, g, 0.1, 0.9, 0.999, 1e-8);
  adam.Step();
  const double expected[] = {1.0 - 0.1 * 3.0 / (3.0 + 1e-8), -2.0 + 0.1 * 0.01 / (0.01 + 1e-8),
                             0.5 - 0.1 * 100.0 / (100.0 + 1e-8)};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i].item<double>(), expected[i], 1e-14);
}

TEST(ScalarAdamTest, MatchesFlatAdamOnOneElement) {
  torch::Tensor p = torch::tensor({0.7}, torch::kDouble);
  torch::Tensor g = torch::zeros({1}, torch::kDouble);
  FlatAdam flat(p, g, 3e-2, 0.9, 0.999, 1e-8);
  ScalarAdam scalar;
  scalar.learning_rate = 3e-2;
  double x = 0.7;
  Rng rng(2);
  for (int k = 0; k < 50; ++k) {
    const double gradient = rng.Normal() * (k % 5 == 0 ? 5.0 : 0.2);
    g[0] = gradient;
    flat.Step();
    x = scalar.Step(x, gradient);
    // Both in double with the same formula: rounding only.
    ASSERT_NEAR(x, p[0].item<double>(), 1e-13) << "step " << k;
  }
  EXPECT_EQ(scalar.steps, 50);
  EXPECT_NE(x, 0.7);
}

TEST(PolyakUpdateTest, IsTheConvexCombinationElementwise) {
  Rng rng(4);
  const torch::Tensor source = RandomTensor(rng, 64, torch::kFloat);
  const torch::Tensor start = RandomTensor(rng, 64, torch::kFloat);
  for (double tau : {0.005, 0.3, 0.9}) {
    torch::Tensor target = start.clone();
    PolyakUpdate(target, source, tau);
    const torch::Tensor expected = (1.0 - tau) * start + tau * source;
    // Float values of order 1: a few ulps (1e-7) of rounding.
    EXPECT_TRUE(torch::allclose(target, expected, 0.0, 1e-6)) << "tau " << tau;
  }
}

TEST(PolyakUpdateTest, TauOneCopiesAndTauZeroLeavesTheTarget) {
  Rng rng(5);
  const torch::Tensor source = RandomTensor(rng, 32, torch::kFloat);
  const torch::Tensor start = RandomTensor(rng, 32, torch::kFloat);
  torch::Tensor target = start.clone();
  PolyakUpdate(target, source, 1.0);
  EXPECT_TRUE(torch::equal(target, source));
  target = start.clone();
  PolyakUpdate(target, source, 0.0);
  EXPECT_TRUE(torch::equal(target, start));
}

TEST(PolyakUpdateTest, DistanceToAConstantSourceShrinksGeometrically) {
  Rng rng(6);
  const torch::Tensor source = RandomTensor(rng, 50, torch::kDouble);
  torch::Tensor target = RandomTensor(rng, 50, torch::kDouble);
  const double tau = 0.05;
  const double d0 = (target - source).norm().item<double>();
  for (int k = 1; k <= 40; ++k) {
    PolyakUpdate(target, source, tau);
    const double d = (target - source).norm().item<double>();
    EXPECT_NEAR(d / d0, std::pow(1.0 - tau, k), 1e-12) << "step " << k;
  }
}

TEST(ClipGradientNormTest, ScalesLargeGradientsToTheMaximumAndReturnsThePreClipNorm) {
  torch::Tensor g = torch::tensor({3.0, 0.0, -4.0}, torch::kDouble);  // norm 5
  EXPECT_DOUBLE_EQ(ClipGradientNorm(g, 1.0), 5.0);
  // Scaled by max_norm / (norm + 1e-6) as torch's clip_grad_norm_: norm 1 - 2e-7.
  EXPECT_NEAR(g.norm().item<double>(), 1.0, 1e-6);
  // Direction kept.
  EXPECT_NEAR(g[0].item<double>() / g[2].item<double>(), -0.75, 1e-14);
  EXPECT_EQ(g[1].item<double>(), 0.0);
}

TEST(ClipGradientNormTest, LeavesSmallGradientsAndDisabledClippingAlone) {
  torch::Tensor g = torch::tensor({0.3, -0.4}, torch::kDouble);  // norm 0.5
  const torch::Tensor before = g.clone();
  EXPECT_DOUBLE_EQ(ClipGradientNorm(g, 1.0), 0.5);
  EXPECT_TRUE(torch::equal(g, before));
  torch::Tensor big = torch::tensor({30.0, -40.0}, torch::kDouble);
  const torch::Tensor big_before = big.clone();
  EXPECT_DOUBLE_EQ(ClipGradientNorm(big, 0.0), 50.0);
  EXPECT_TRUE(torch::equal(big, big_before));
}

}  // namespace
}  // namespace sloshdock::rl
