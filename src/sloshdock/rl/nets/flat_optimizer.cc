#include "sloshdock/rl/nets/flat_optimizer.h"

#include <torch/utils.h>

#include <cmath>

#include "sloshdock/common/error.h"

namespace sloshdock::rl {

FlatAdam::FlatAdam(torch::Tensor parameters, torch::Tensor gradients, double learning_rate,
                   double beta1, double beta2, double epsilon)
    : parameters_(std::move(parameters)),
      gradients_(std::move(gradients)),
      m_(torch::zeros_like(parameters_)),
      v_(torch::zeros_like(parameters_)),
      learning_rate_(learning_rate),
      beta1_(beta1),
      beta2_(beta2),
      epsilon_(epsilon) {
  SLOSHDOCK_ASSERT(parameters_.sizes() == gradients_.sizes(), "gradient buffer shape");
}

void FlatAdam::Step() {
  torch::NoGradGuard no_grad;
  ++steps_;
  const double t = static_cast<double>(steps_);
  const double bias1 = 1.0 - std::pow(beta1_, t);
  const double bias2 = 1.0 - std::pow(beta2_, t);
  m_.mul_(beta1_).add_(gradients_, 1.0 - beta1_);
  v_.mul_(beta2_).addcmul_(gradients_, gradients_, 1.0 - beta2_);
  torch::Tensor denominator = torch::sqrt(v_).div_(std::sqrt(bias2)).add_(epsilon_);
  parameters_.addcdiv_(m_, denominator, -learning_rate_ / bias1);
}

double ScalarAdam::Step(double parameter, double gradient) {
  ++steps;
  const double t = static_cast<double>(steps);
  m = beta1 * m + (1.0 - beta1) * gradient;
  v = beta2 * v + (1.0 - beta2) * gradient * gradient;
  const double m_hat = m / (1.0 - std::pow(beta1, t));
  const double v_hat = v / (1.0 - std::pow(beta2, t));
  return parameter - learning_rate * m_hat / (std::sqrt(v_hat) + epsilon);
}

void PolyakUpdate(torch::Tensor& target, const torch::Tensor& source, double tau) {
  torch::NoGradGuard no_grad;
  target.lerp_(source, tau);
}

double ClipGradientNorm(torch::Tensor& gradients, double max_norm) {
  torch::NoGradGuard no_grad;
  const double norm = gradients.norm().item<double>();
  if (max_norm > 0.0 && norm > max_norm) gradients.mul_(max_norm / (norm + 1e-6));
  return norm;
}

}  // namespace sloshdock::rl
