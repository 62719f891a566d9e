// Log-probabilities of the agents' action distributions (internal to sloshdock::rl, torch).
//
// PPO samples u ~ N(mean, std) and acts with clip(u, -1, 1) or tanh(u); SAC samples the
// squashed Gaussian a = tanh(u) with std = softplus(raw) + min_std (paper Table I), whose
// density on (-1, 1)^d is N(u; mean, std) / prod(1 - tanh(u_i)^2).
#pragma once

#include <torch/types.h>

namespace sloshdock::rl {

// log N(u; mean, std) summed over the last dimension.
torch::Tensor GaussianLogProb(const torch::Tensor& u, const torch::Tensor& mean,
                              const torch::Tensor& std);

// log |d tanh(u) / du| = log(1 - tanh(u)^2), in the overflow-free form
// 2 (log 2 - u - softplus(-2 u)), summed over the last dimension.
torch::Tensor TanhLogDetJacobian(const torch::Tensor& u);
// The same per element, not summed.
torch::Tensor TanhLogDetJacobianTerms(const torch::Tensor& u);

// Log-density of a = tanh(u) for u ~ N(mean, std): GaussianLogProb - TanhLogDetJacobian.
torch::Tensor SquashedGaussianLogProb(const torch::Tensor& u, const torch::Tensor& mean,
                                      const torch::Tensor& std);

// softplus(raw) + min_std: the positive standard deviation of SAC's actor.
torch::Tensor SoftplusStd(const torch::Tensor& raw, double min_std);

// Entropy of N(mean, std) summed over the last dimension: sum(log std) + d/2 log(2 pi e).
torch::Tensor GaussianEntropy(const torch::Tensor& log_std);

}  // namespace sloshdock::rl
