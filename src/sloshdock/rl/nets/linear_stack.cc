#include "sloshdock/rl/nets/linear_stack.h"

#include <torch/nn/init.h>
#include <torch/utils.h>

#include <cmath>
#include <sstream>

#include "sloshdock/common/error.h"

namespace sloshdock::rl {

std::vector<int> LinearStackSpec::Widths() const {
  std::vector<int> widths;
  widths.push_back(input_dim);
  widths.insert(widths.end(), hidden.begin(), hidden.end());
  widths.push_back(output_dim);
  return widths;
}

std::int64_t LinearStackSpec::ParameterCount() const {
  const std::vector<int> widths = Widths();
  std::int64_t count = 0;
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    count += static_cast<std::int64_t>(widths[l] + 1) * widths[l + 1];
  }
  return count * ensemble;
}

std::string LinearStackSpec::Describe() const {
  std::ostringstream out;
  out << ensemble << " x ";
  const std::vector<int> widths = Widths();
  for (std::size_t l = 0; l < widths.size(); ++l) out << (l ? "-" : "") << widths[l];
  out << (activation == Activation::kTanh ? " tanh" : " relu");
  return out.str();
}

LinearStack::LinearStack(const LinearStackSpec& spec, const torch::Tensor& parameters,
                         const torch::Tensor& gradients, std::int64_t offset)
    : spec_(spec) {
  SLOSHDOCK_ASSERT(spec.ensemble >= 1 && spec.input_dim >= 1 && spec.output_dim >= 1,
                   "bad network shape");
  SLOSHDOCK_ASSERT(parameters.dim() == 1 && offset + spec.ParameterCount() <= parameters.numel(),
                   "parameter buffer too small");
  const bool trainable = gradients.defined();
  const std::vector<int> widths = spec.Widths();
  const std::int64_t e = spec.ensemble;
  std::int64_t at = offset;
  // Each weight and bias is a detached view into the flat buffer (shared storage), and its
  // gradient a view into the flat gradient buffer, so autograd accumulates in place there.
  auto take = [&](std::vector<std::int64_t> shape) {
    std::int64_t n = 1;
    for (std::int64_t s : shape) n *= s;
    torch::Tensor view = parameters.narrow(0, at, n).view(shape).detach();
    if (trainable) {
      view.set_requires_grad(true);
      view.mutable_grad() = gradients.narrow(0, at, n).view(shape);
    }
    at += n;
    return view;
  };
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    const std::int64_t in = widths[l];
    const std::int64_t out = widths[l + 1];
    if (e == 1) {
      weights_.push_back(take({in, out}));
      biases_.push_back(take({out}));
    } else {
      weights_.push_back(take({e, in, out}));
      biases_.push_back(take({e, 1, out}));
    }
  }
}

torch::Tensor LinearStack::Forward(const torch::Tensor& x) const {
  torch::Tensor h = x;
  const std::size_t layers = weights_.size();
  for (std::size_t l = 0; l < layers; ++l) {
    if (spec_.ensemble == 1) {
      h = torch::addmm(biases_[l], h, weights_[l]);
    } else {
      if (h.dim() == 2) h = h.unsqueeze(0).expand({spec_.ensemble, h.size(0), h.size(1)});
      h = torch::baddbmm(biases_[l], h, weights_[l]);
    }
    if (l + 1 < layers) h = spec_.activation == Activation::kTanh ? torch::tanh(h) : torch::relu(h);
  }
  return h;
}

void LinearStack::InitializeOrthogonal(double hidden_gain, double output_gain) {
  torch::NoGradGuard no_grad;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    const double gain = l + 1 < weights_.size() ? hidden_gain : output_gain;
    // torch's orthogonal_ works on [out, in]; each ensemble member gets its own matrix.
    const std::int64_t members = spec_.ensemble;
    for (std::int64_t m = 0; m < members; ++m) {
      torch::Tensor w = members == 1 ? weights_[l] : weights_[l][m];
      torch::Tensor q = torch::empty({w.size(1), w.size(0)});
      torch::nn::init::orthogonal_(q, gain);
      w.copy_(q.t());
    }
    biases_[l].zero_();
  }
}

void LinearStack::InitializeUniformFanIn() {
  torch::NoGradGuard no_grad;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    const std::int64_t fan_in = weights_[l].size(spec_.ensemble == 1 ? 0 : 1);
    const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
    weights_[l].uniform_(-bound, bound);
    biases_[l].uniform_(-bound, bound);
  }
}

}  // namespace sloshdock::rl
