// Compiled with -ffp-contract=off (the project-wide flag, CMakeLists.txt).
#include "sloshdock/rl/nets/mlp_evaluator.h"

#include <algorithm>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"

namespace sloshdock::rl {

long MlpEvaluator::ParameterCount(const std::vector<int>& widths) {
  long count = 0;
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) count += static_cast<long>(widths[l] + 1) * widths[l + 1];
  return count;
}

MlpEvaluator::MlpEvaluator(const std::vector<int>& widths, Activation hidden_activation,
                           const float* parameters)
    : widths_(widths), activation_(hidden_activation) {
  if (widths.size() < 2) throw InputError("a network needs an input and an output layer");
  for (std::size_t l = 0; l < widths.size(); ++l) {
    if (widths[l] < 1 || widths[l] > kMaxWidth) {
      throw InputError("network layer " + std::to_string(l) + " has width " + std::to_string(widths[l]) +
                       "; allowed: 1 to " + std::to_string(kMaxWidth));
    }
  }
  const float* at = parameters;
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    const std::size_t in = widths[l];
    const std::size_t out = widths[l + 1];
    weights_.emplace_back(at, at + in * out);
    at += in * out;
    biases_.emplace_back(at, at + out);
    at += out;
  }
}

void MlpEvaluator::Evaluate(const double* input, double* output) const {
  SLOSHDOCK_ASSERT(!widths_.empty(), "MlpEvaluator used before construction");
  double buffer_a[kMaxWidth];
  double buffer_b[kMaxWidth];
  const double* x = input;
  const std::size_t layers = weights_.size();
  for (std::size_t l = 0; l < layers; ++l) {
    const int in = widths_[l];
    const int out = widths_[l + 1];
    double* h = l + 1 == layers ? output : (x == buffer_a ? buffer_b : buffer_a);
    const double* w = weights_[l].data();
    const double* b = biases_[l].data();
    // h_j = b_j + x_0 w_0j + x_1 w_1j + ...: every h_j is summed in input order. Four inputs
    // are taken per pass over h (fewer loads and stores of h), each added in turn, so the
    // order of every sum is the same as one input per pass.
    for (int j = 0; j < out; ++j) h[j] = b[j];
    int i = 0;
    for (; i + 4 <= in; i += 4) {
      const double x0 = x[i];
      const double x1 = x[i + 1];
      const double x2 = x[i + 2];
      const double x3 = x[i + 3];
      const double* r0 = w + static_cast<std::size_t>(i) * out;
      const double* r1 = r0 + out;
      const double* r2 = r1 + out;
      const double* r3 = r2 + out;
      for (int j = 0; j < out; ++j) {
        double sum = h[j];
        sum += r0[j] * x0;
        sum += r1[j] * x1;
        sum += r2[j] * x2;
        sum += r3[j] * x3;
        h[j] = sum;
      }
    }
    for (; i < in; ++i) {
      const double xi = x[i];
      const double* row = w + static_cast<std::size_t>(i) * out;
      for (int j = 0; j < out; ++j) h[j] += row[j] * xi;
    }
    if (l + 1 < layers) {
      if (activation_ == Activation::kTanh) {
        for (int j = 0; j < out; ++j) h[j] = portable::Tanh(h[j]);
      } else {
        for (int j = 0; j < out; ++j) h[j] = std::max(h[j], 0.0);
      }
    }
    x = h;
  }
}

}  // namespace sloshdock::rl
