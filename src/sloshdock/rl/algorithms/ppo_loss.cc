#include "sloshdock/rl/algorithms/ppo_loss.h"

#include <torch/utils.h>

namespace sloshdock::rl {

torch::Tensor ClippedSurrogateLoss(const torch::Tensor& ratio, const torch::Tensor& advantages,
                                   double clip_coef) {
  const torch::Tensor unclipped = -advantages * ratio;
  const torch::Tensor clipped = -advantages * torch::clamp(ratio, 1.0 - clip_coef, 1.0 + clip_coef);
  return torch::max(unclipped, clipped).mean();
}

double ApproximateKl(const torch::Tensor& log_ratio) {
  torch::NoGradGuard no_grad;
  return (torch::exp(log_ratio) - 1.0 - log_ratio).mean().item<double>();
}

double ClipFraction(const torch::Tensor& ratio, double clip_coef) {
  torch::NoGradGuard no_grad;
  return ((ratio - 1.0).abs() > clip_coef).to(torch::kFloat).mean().item<double>();
}

}  // namespace sloshdock::rl
