#include "sloshdock/rl/nets/gaussian_policy.h"

#include <cmath>

namespace sloshdock::rl {

torch::Tensor GaussianLogProb(const torch::Tensor& u, const torch::Tensor& mean,
                              const torch::Tensor& std) {
  const double half_log_two_pi = 0.5 * std::log(2.0 * M_PI);
  const torch::Tensor z = (u - mean) / std;
  return (-0.5 * z * z - torch::log(std) - half_log_two_pi).sum(-1);
}

torch::Tensor TanhLogDetJacobianTerms(const torch::Tensor& u) {
  return 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
}

torch::Tensor TanhLogDetJacobian(const torch::Tensor& u) {
  return TanhLogDetJacobianTerms(u).sum(-1);
}

torch::Tensor SquashedGaussianLogProb(const torch::Tensor& u, const torch::Tensor& mean,
                                      const torch::Tensor& std) {
  return GaussianLogProb(u, mean, std) - TanhLogDetJacobian(u);
}

torch::Tensor SoftplusStd(const torch::Tensor& raw, double min_std) {
  return torch::softplus(raw) + min_std;
}

torch::Tensor GaussianEntropy(const torch::Tensor& log_std) {
  const double half_log_two_pi_e = 0.5 * std::log(2.0 * M_PI * M_E);
  return (log_std + half_log_two_pi_e).sum(-1);
}

}  // namespace sloshdock::rl
