// The flat-buffer MLP ensemble: parameter count, forward against a hand-written matmul/tanh
// chain on the documented layout, gradients landing in the flat gradient buffer (checked with
// central finite differences in double), the E = 2 ensemble against two E = 1 networks, the
// no-grad alias, and the initialisers.
#include "sloshdock/rl/nets/linear_stack.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/types.h>
#include <torch/utils.h>

#include <cmath>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"

namespace sloshdock::rl {
namespace {

const auto kDouble = torch::dtype(torch::kDouble);

torch::Tensor RandomTensor(Rng& rng, std::vector<std::int64_t> shape, double scale = 1.0) {
  torch::Tensor t = torch::empty(shape, kDouble);
  double* p = t.data_ptr<double>();
  for (std::int64_t i = 0; i < t.numel(); ++i) p[i] = scale * rng.Normal();
  return t;
}

LinearStackSpec SmallSpec(int ensemble = 1, Activation activation = Activation::kTanh) {
  LinearStackSpec spec;
  spec.ensemble = ensemble;
  spec.input_dim = 3;
  spec.hidden = {4, 5};
  spec.output_dim = 2;
  spec.activation = activation;
  return spec;
}

// The layout the checkpoints rely on (linear_stack.cc): per layer, the weight [in, out]
// (E > 1: [E, in, out]) then the bias [out] (E > 1: [E, 1, out]), row-major, contiguous.
// Evaluates member `member` of the ensemble by hand: h = act(h W + b), no activation last.
torch::Tensor HandForward(const LinearStackSpec& spec, const torch::Tensor& flat, int member,
                          torch::Tensor x) {
  std::vector<int> widths = {spec.input_dim};
  widths.insert(widths.end(), spec.hidden.begin(), spec.hidden.end());
  widths.push_back(spec.output_dim);
  std::int64_t at = 0;
  const std::int64_t e = spec.ensemble;
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    const std::int64_t in = widths[l], out = widths[l + 1];
    const torch::Tensor w = flat.narrow(0, at + member * in * out, in * out).view({in, out});
    at += e * in * out;
    const torch::Tensor b = flat.narrow(0, at + member * out, out);
    at += e * out;
    x = torch::matmul(x, w) + b;
    if (l + 2 < widths.size()) {
      x = spec.activation == Activation::kTanh ? torch::tanh(x) : torch::relu(x);
    }
  }
  return x;
}

TEST(LinearStackSpecTest, ParameterCountOfKnownShapes) {
  // (3 + 1) * 4 + (4 + 1) * 5 + (5 + 1) * 2 = 16 + 25 + 12 = 53 per network.
  EXPECT_EQ(SmallSpec(1).ParameterCount(), 53);
  EXPECT_EQ(SmallSpec(2).ParameterCount(), 106);
  // Paper Table I PPO actor on a 3-dim observation: (3+1)*128 + (128+1)*64 + (64+1)*1.
  LinearStackSpec actor{1, 3, {128, 64}, 1, Activation::kTanh};
  EXPECT_EQ(actor.ParameterCount(), 512 + 8256 + 65);
  // No hidden layer: one affine map.
  LinearStackSpec affine{1, 7, {}, 2, Activation::kRelu};
  EXPECT_EQ(affine.ParameterCount(), 16);
  EXPECT_EQ(SmallSpec(2).Describe(), "2 x 3-4-5-2 tanh");
  EXPECT_EQ(affine.Describe(), "1 x 7-2 relu");
}

TEST(LinearStackSpecTest, ParseActivation) {
  EXPECT_EQ(ParseActivation("tanh"), Activation::kTanh);
  EXPECT_EQ(ParseActivation("relu"), Activation::kRelu);
  EXPECT_THROW(ParseActivation("sigmoid"), InputError);
}

TEST(LinearStackTest, ForwardEqualsTheHandWrittenChain) {
  for (Activation activation : {Activation::kTanh, Activation::kRelu}) {
    Rng rng(1);
    const LinearStackSpec spec = SmallSpec(1, activation);
    torch::Tensor flat = RandomTensor(rng, {spec.ParameterCount()});
    const LinearStack stack(spec, flat, torch::zeros_like(flat));
    const torch::Tensor x = RandomTensor(rng, {6, 3});
    const torch::Tensor y = stack.Forward(x);
    ASSERT_EQ(y.sizes(), torch::IntArrayRef({6, 2}));
    // Same operations in double in another order (addmm vs matmul + add): rounding only.
    EXPECT_TRUE(torch::allclose(y, HandForward(spec, flat, 0, x), 0.0, 1e-12));
  }
}

TEST(LinearStackTest, ViewsShareTheFlatBufferAndHonourTheOffset) {
  Rng rng(2);
  const LinearStackSpec spec = SmallSpec();
  const std::int64_t count = spec.ParameterCount();
  torch::Tensor flat = RandomTensor(rng, {count + 10});
  const LinearStack stack(spec, flat, torch::Tensor(), 10);
  const torch::Tensor x = RandomTensor(rng, {4, 3});
  EXPECT_TRUE(torch::allclose(stack.Forward(x), HandForward(spec, flat.narrow(0, 10, count), 0, x),
                              0.0, 1e-12));
  // Editing the buffer in place changes the network (views, not copies).
  flat.narrow(0, 10, count).mul_(0.5);
  EXPECT_TRUE(torch::allclose(stack.Forward(x), HandForward(spec, flat.narrow(0, 10, count), 0, x),
                              0.0, 1e-12));
}

TEST(LinearStackTest, GradientsLandInTheFlatBufferAndMatchFiniteDifferences) {
  Rng rng(3);
  const LinearStackSpec spec = SmallSpec();
  const std::int64_t count = spec.ParameterCount();
  // Two networks in one buffer (as PPO's actor and critic): the second at offset `count`.
  torch::Tensor flat = RandomTensor(rng, {2 * count}, 0.7);
  torch::Tensor gradients = torch::zeros_like(flat);
  const LinearStack first(spec, flat, gradients, 0);
  const LinearStack second(spec, flat, gradients, count);
  const torch::Tensor x = RandomTensor(rng, {5, 3});
  const torch::Tensor weights = RandomTensor(rng, {5, 2});
  // loss = sum(c * f(x)) of the second network only.
  auto loss_of = [&](const torch::Tensor& parameters) {
    return (HandForward(spec, parameters.narrow(0, count, count), 0, x) * weights)
        .sum()
        .item<double>();
  };
  (second.Forward(x) * weights).sum().backward();
  // The first network's part of the buffer received nothing.
  EXPECT_EQ(gradients.narrow(0, 0, count).abs().max().item<double>(), 0.0);
  // Central differences in double, h = 1e-6: truncation ~h^2 and rounding ~1e-16 / h, both
  // far below 1e-7, while the gradients are of order 0.1-1.
  const double h = 1e-6;
  for (std::int64_t i = count; i < 2 * count; ++i) {
    torch::Tensor plus = flat.clone(), minus = flat.clone();
    plus[i] += h;
    minus[i] -= h;
    const double numeric = (loss_of(plus) - loss_of(minus)) / (2 * h);
    EXPECT_NEAR(gradients[i].item<double>(), numeric, 1e-7) << "parameter " << i;
  }
  EXPECT_GT(gradients.abs().max().item<double>(), 0.01);
  // A second backward accumulates (the training code zeroes the buffer before each step).
  const torch::Tensor once = gradients.clone();
  (second.Forward(x) * weights).sum().backward();
  EXPECT_TRUE(torch::allclose(gradients, 2.0 * once, 0.0, 1e-12));
  // The first network's gradients go to its own part.
  gradients.zero_();
  first.Forward(x).sum().backward();
  EXPECT_GT(gradients.narrow(0, 0, count).abs().max().item<double>(), 0.0);
  EXPECT_EQ(gradients.narrow(0, count, count).abs().max().item<double>(), 0.0);
}

TEST(LinearStackTest, EnsembleEqualsSeparateNetworksOnTheirParameterSlices) {
  Rng rng(4);
  const LinearStackSpec spec2 = SmallSpec(2);
  const LinearStackSpec spec1 = SmallSpec(1);
  torch::Tensor flat = RandomTensor(rng, {spec2.ParameterCount()});
  const LinearStack ensemble(spec2, flat, torch::zeros_like(flat));
  // Gather each member's weights and biases into its own E = 1 buffer.
  std::vector<torch::Tensor> members(2);
  for (int m = 0; m < 2; ++m) {
    std::vector<torch::Tensor> pieces;
    const std::vector<int> widths = {3, 4, 5, 2};
    std::int64_t at = 0;
    for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
      const std::int64_t in = widths[l], out = widths[l + 1];
      pieces.push_back(flat.narrow(0, at + m * in * out, in * out));
      at += 2 * in * out;
      pieces.push_back(flat.narrow(0, at + m * out, out));
      at += 2 * out;
    }
    members[m] = torch::cat(pieces);
    ASSERT_EQ(members[m].numel(), spec1.ParameterCount());
  }
  const LinearStack member0(spec1, members[0], torch::Tensor());
  const LinearStack member1(spec1, members[1], torch::Tensor());

  // Shared input [B, in] -> [E, B, out].
  const torch::Tensor x = RandomTensor(rng, {7, 3});
  const torch::Tensor y = ensemble.Forward(x);
  ASSERT_EQ(y.sizes(), torch::IntArrayRef({2, 7, 2}));
  EXPECT_TRUE(torch::allclose(y[0], member0.Forward(x), 0.0, 1e-12));
  EXPECT_TRUE(torch::allclose(y[1], member1.Forward(x), 0.0, 1e-12));
  EXPECT_FALSE(torch::allclose(y[0], y[1], 0.0, 1e-3));  // the members really differ

  // Per-member input [E, B, in].
  const torch::Tensor xs = RandomTensor(rng, {2, 7, 3});
  const torch::Tensor ys = ensemble.Forward(xs);
  EXPECT_TRUE(torch::allclose(ys[0], member0.Forward(xs[0]), 0.0, 1e-12));
  EXPECT_TRUE(torch::allclose(ys[1], member1.Forward(xs[1]), 0.0, 1e-12));
}

TEST(LinearStackTest, NoGradAliasComputesTheSameOutputWithoutParameterGradients) {
  Rng rng(5);
  const LinearStackSpec spec = SmallSpec();
  torch::Tensor flat = RandomTensor(rng, {spec.ParameterCount()});
  torch::Tensor gradients = torch::zeros_like(flat);
  const LinearStack trainable(spec, flat, gradients);
  const LinearStack alias(spec, flat, torch::Tensor());
  const torch::Tensor x = RandomTensor(rng, {3, 3});
  const torch::Tensor y = alias.Forward(x);
  EXPECT_FALSE(y.requires_grad());
  EXPECT_TRUE(torch::equal(y, trainable.Forward(x).detach()));

  // As SAC's actor loss through the critics: the gradient reaches the input, not the weights.
  torch::Tensor input = x.clone().set_requires_grad(true);
  alias.Forward(input).sum().backward();
  ASSERT_TRUE(input.grad().defined());
  EXPECT_GT(input.grad().abs().max().item<double>(), 0.0);
  EXPECT_EQ(gradients.abs().max().item<double>(), 0.0);
}

TEST(LinearStackTest, OrthogonalInitialisationHasScaledOrthonormalWeightsAndZeroBiases) {
  torch::manual_seed(0);
  const LinearStackSpec spec{2, 3, {8}, 2, Activation::kTanh};
  torch::Tensor flat = torch::full({spec.ParameterCount()}, 7.0);
  LinearStack stack(spec, flat, torch::zeros_like(flat));
  stack.InitializeOrthogonal(std::sqrt(2.0), 0.01);
  // Layout [E, in, out] weight then [E, 1, out] bias per layer.
  const torch::Tensor w1 = flat.narrow(0, 0, 2 * 3 * 8).view({2, 3, 8});
  const torch::Tensor b1 = flat.narrow(0, 48, 16);
  const torch::Tensor w2 = flat.narrow(0, 64, 2 * 8 * 2).view({2, 8, 2});
  const torch::Tensor b2 = flat.narrow(0, 96, 4);
  for (int m = 0; m < 2; ++m) {
    // in < out: the rows are orthogonal with norm gain; in > out: the columns.
    EXPECT_TRUE(torch::allclose(torch::matmul(w1[m], w1[m].t()), 2.0 * torch::eye(3), 0.0, 1e-5));
    EXPECT_TRUE(
        torch::allclose(torch::matmul(w2[m].t(), w2[m]), 1e-4 * torch::eye(2), 0.0, 1e-9));
  }
  EXPECT_FALSE(torch::allclose(w1[0], w1[1]));  // each member its own matrix
  EXPECT_EQ(b1.abs().max().item<float>(), 0.0f);
  EXPECT_EQ(b2.abs().max().item<float>(), 0.0f);
}

TEST(LinearStackTest, UniformFanInInitialisationStaysWithinTheBounds) {
  torch::manual_seed(0);
  const LinearStackSpec spec{1, 4, {16}, 3, Activation::kRelu};
  torch::Tensor flat = torch::full({spec.ParameterCount()}, 7.0);
  LinearStack stack(spec, flat, torch::Tensor());
  stack.InitializeUniformFanIn();
  const torch::Tensor layer1 = flat.narrow(0, 0, 4 * 16 + 16);       // fan_in 4: bound 0.5
  const torch::Tensor layer2 = flat.narrow(0, 80, 16 * 3 + 3);       // fan_in 16: bound 0.25
  EXPECT_LE(layer1.abs().max().item<float>(), 0.5f);
  EXPECT_GT(layer1.abs().max().item<float>(), 0.4f);  // spread over the range, not all small
  EXPECT_LE(layer2.abs().max().item<float>(), 0.25f);
  EXPECT_GT(layer2.abs().max().item<float>(), 0.15f);
}

}  // namespace
}  // namespace sloshdock::rl
