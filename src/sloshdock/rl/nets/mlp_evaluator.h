// The forward pass of a trained actor network, computed the same way on every x86-64
// processor: the inference path of exported policies (rl::Policy::Act).
//
// libtorch's forward goes through OpenBLAS, which picks its matrix kernels at run time from the
// processor (OPENBLAS_CORETYPE shows it), and a last-bit difference in an action grows over a
// 10 000-step episode. This evaluator instead:
// - holds the weights in double (the float weights convert exactly) and computes in double;
// - sums every dot product in one fixed order (bias first, then input 0, 1, 2, ...), in plain
//   loops compiled with -ffp-contract=off (no multiply-add fusion; the loops may be vectorised
//   across outputs, which does not reorder any sum);
// - uses common/portable_math.h's Tanh, not libm's (glibc picks FMA variants at run time);
// - allocates nothing per call: the layer values live in two stack buffers of kMaxWidth.
// Torch-free, so the CLI's flying code needs no torch headers.
#pragma once

#include <vector>

#include "sloshdock/rl/nets/activation.h"

namespace sloshdock::rl {

class MlpEvaluator {
 public:
  // Widest layer the stack buffers hold.
  static constexpr int kMaxWidth = 1024;

  MlpEvaluator() = default;
  // `widths` = {input, hidden..., output} (each in [1, kMaxWidth], at least input and output);
  // `parameters` holds, layer after layer, the weights as [in][out] (row-major) and then the
  // bias [out]: the layout of rl::LinearStack with one network. Throws InputError for a width
  // out of range.
  MlpEvaluator(const std::vector<int>& widths, Activation hidden_activation, const float* parameters);

  int input_dim() const { return widths_.empty() ? 0 : widths_.front(); }
  int output_dim() const { return widths_.empty() ? 0 : widths_.back(); }
  // Number of floats `parameters` must hold for `widths`.
  static long ParameterCount(const std::vector<int>& widths);

  // output[0..output_dim) = network(input[0..input_dim)). Thread-safe (const, no shared scratch).
  void Evaluate(const double* input, double* output) const;

 private:
  std::vector<int> widths_;
  Activation activation_ = Activation::kTanh;
  std::vector<std::vector<double>> weights_;  // per layer, [in][out] row-major
  std::vector<std::vector<double>> biases_;   // per layer, [out]
};

}  // namespace sloshdock::rl
