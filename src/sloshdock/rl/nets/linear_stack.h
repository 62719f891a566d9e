// The multilayer perceptrons of the agents (paper Table I), as an ensemble of E identical-shape
// networks whose parameters live in one flat buffer.
//
// Internal to sloshdock::rl (includes torch). Keeping every parameter of a network as a view
// into one contiguous float tensor makes the optimiser step, the gradient reset, the gradient
// norm and the Polyak update one tensor operation each, which is what makes small-network RL
// fast on a CPU. E = 2 holds SAC's twin critics: both are evaluated by one batched matrix
// product per layer.
#pragma once

#include <torch/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sloshdock/rl/nets/activation.h"

namespace sloshdock::rl {

struct LinearStackSpec {
  int ensemble = 1;          // E: independent networks of the same shape
  int input_dim = 0;
  std::vector<int> hidden;   // widths of the hidden layers
  int output_dim = 0;
  Activation activation = Activation::kTanh;

  // {input_dim, hidden..., output_dim}.
  std::vector<int> Widths() const;
  // Number of floats of all weights and biases of all E networks.
  std::int64_t ParameterCount() const;
  // "E x in-h1-h2-out tanh", for messages and checkpoint checks.
  std::string Describe() const;
};

class LinearStack {
 public:
  LinearStack() = default;
  // Views `parameters` (1-D float, ParameterCount() values starting at `offset`) as the
  // weights and biases. With a defined `gradients` tensor of the same size the views require
  // grad and accumulate their gradients into it; otherwise they are constants (a no-grad alias
  // of the same storage, used to evaluate a network without computing its gradients).
  LinearStack(const LinearStackSpec& spec, const torch::Tensor& parameters,
              const torch::Tensor& gradients, std::int64_t offset = 0);

  const LinearStackSpec& spec() const { return spec_; }

  // E = 1: x [B, in] -> [B, out]. E > 1: x [B, in] (shared input) or [E, B, in] -> [E, B, out].
  torch::Tensor Forward(const torch::Tensor& x) const;

  // Orthogonal weights with gain `hidden_gain` (last layer `output_gain`) and zero biases, as
  // CleanRL's PPO (uses torch's global generator: seed it with torch::manual_seed first).
  void InitializeOrthogonal(double hidden_gain, double output_gain);
  // U(-1/sqrt(fan_in), 1/sqrt(fan_in)) weights and biases: torch.nn.Linear's default.
  void InitializeUniformFanIn();

 private:
  LinearStackSpec spec_;
  std::vector<torch::Tensor> weights_;  // E = 1: [in, out]; E > 1: [E, in, out]
  std::vector<torch::Tensor> biases_;   // E = 1: [out];     E > 1: [E, 1, out]
};

}  // namespace sloshdock::rl
