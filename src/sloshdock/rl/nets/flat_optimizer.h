// Optimiser steps on one flat parameter tensor (see linear_stack.h): Adam, the Polyak average
// of target networks and gradient-norm clipping, each a handful of tensor operations.
//
// Internal to sloshdock::rl (includes torch).
#pragma once

#include <torch/types.h>

#include <cstdint>

namespace sloshdock::rl {

// Adam as torch.optim.Adam (no AMSGrad, no weight decay): m = b1 m + (1 - b1) g,
// v = b2 v + (1 - b2) g^2, p -= lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
class FlatAdam {
 public:
  FlatAdam() = default;
  FlatAdam(torch::Tensor parameters, torch::Tensor gradients, double learning_rate,
           double beta1 = 0.9, double beta2 = 0.999, double epsilon = 1e-8);

  // One step from the current gradients.
  void Step();
  void set_learning_rate(double learning_rate) { learning_rate_ = learning_rate; }
  double learning_rate() const { return learning_rate_; }

  // State for checkpoints.
  std::int64_t steps() const { return steps_; }
  torch::Tensor& first_moment() { return m_; }
  torch::Tensor& second_moment() { return v_; }
  void set_steps(std::int64_t steps) { steps_ = steps; }

 private:
  torch::Tensor parameters_;
  torch::Tensor gradients_;
  torch::Tensor m_;
  torch::Tensor v_;
  double learning_rate_ = 1e-3;
  double beta1_ = 0.9;
  double beta2_ = 0.999;
  double epsilon_ = 1e-8;
  std::int64_t steps_ = 0;
};

// The same Adam on one scalar parameter in double (SAC's log alpha), without tensor overhead.
struct ScalarAdam {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double m = 0.0;
  double v = 0.0;
  std::int64_t steps = 0;
  // Returns the updated parameter.
  double Step(double parameter, double gradient);
};

// target <- (1 - tau) target + tau source (eq. 14's soft target update).
void PolyakUpdate(torch::Tensor& target, const torch::Tensor& source, double tau);

// Scales `gradients` in place so that its 2-norm is at most max_norm (when max_norm > 0) and
// returns the norm before scaling.
double ClipGradientNorm(torch::Tensor& gradients, double max_norm);

}  // namespace sloshdock::rl
