// PPO's clipped surrogate (paper eq. 7) and its diagnostics (internal to sloshdock::rl, torch).
#pragma once

#include <torch/types.h>

namespace sloshdock::rl {

// L = mean(max(-A r, -A clip(r, 1 - eps, 1 + eps))): the negated clipped surrogate objective
// (minimised), for probability ratios r and advantages A of the same shape.
torch::Tensor ClippedSurrogateLoss(const torch::Tensor& ratio, const torch::Tensor& advantages,
                                   double clip_coef);

// The low-variance KL estimate mean((r - 1) - log r) from the log-ratios.
double ApproximateKl(const torch::Tensor& log_ratio);

// Fraction of ratios outside [1 - eps, 1 + eps].
double ClipFraction(const torch::Tensor& ratio, double clip_coef);

}  // namespace sloshdock::rl
