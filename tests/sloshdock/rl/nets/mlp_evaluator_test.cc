// The portable evaluator of trained actors (rl/nets/mlp_evaluator.h): a network small enough to
// work out by hand, and every shipped policy against libtorch's forward of the same weights.
#include "sloshdock/rl/nets/mlp_evaluator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/rl/algorithms/policy.h"

namespace sloshdock::rl {
namespace {

namespace fs = std::filesystem;

TEST(MlpEvaluator, ComputesAOneHiddenLayerNetworkByHand) {
  // 2 -> 2 (tanh) -> 1, with weights that floats hold exactly. Layout per layer: weights
  // [in][out], then bias [out].
  const std::vector<float> parameters = {0.5f, -1.0f,  // input 0 to hidden 0, 1
                                         2.0f, 0.25f,  // input 1 to hidden 0, 1
                                         0.125f, -0.25f,  // hidden biases
                                         1.5f, -3.0f,  // hidden 0, 1 to output
                                         0.75f};       // output bias
  const MlpEvaluator net({2, 2, 1}, Activation::kTanh, parameters.data());
  const double x[2] = {0.3, -0.4};
  double y = 0.0;
  net.Evaluate(x, &y);
  const double h0 = std::tanh(0.125 + 0.3 * 0.5 + -0.4 * 2.0);
  const double h1 = std::tanh(-0.25 + 0.3 * -1.0 + -0.4 * 0.25);
  EXPECT_NEAR(y, 0.75 + 1.5 * h0 - 3.0 * h1, 1e-15);

  const MlpEvaluator relu({2, 2, 1}, Activation::kRelu, parameters.data());
  relu.Evaluate(x, &y);
  EXPECT_NEAR(y, 0.75 + 1.5 * 0.0 - 3.0 * 0.0, 1e-15);  // both pre-activations are negative
  EXPECT_EQ(MlpEvaluator::ParameterCount({2, 2, 1}), 9);
}

TEST(MlpEvaluator, RefusesALayerWiderThanItsBuffers) {
  const std::vector<float> parameters(MlpEvaluator::ParameterCount({2, MlpEvaluator::kMaxWidth + 1, 1}));
  EXPECT_THROW(MlpEvaluator({2, MlpEvaluator::kMaxWidth + 1, 1}, Activation::kTanh, parameters.data()),
               InputError);
  EXPECT_THROW(MlpEvaluator({2}, Activation::kTanh, parameters.data()), InputError);
}

// Every policy.pt under models/: the portable means agree with libtorch's forward of the same
// weights to 1e-6 (relative above 1) on random observations of mixed scales. The comparison is
// with libtorch in double, the portable path's precision; libtorch's float forward (what
// training computes) is printed beside it: it differs by its own float rounding.
TEST(MlpEvaluator, AgreesWithLibtorchOnEveryShippedPolicy) {
  const fs::path models = fs::path(SLOSHDOCK_SOURCE_DIR) / "models";
  std::mt19937_64 engine(2026);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> log_scale(-2.0, 2.0);
  auto difference = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
  };
  int count = 0;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(models)) {
    if (entry.path().filename() != "policy.pt") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    const Policy policy = Policy::Load(entry.path().string());
    Eigen::VectorXd observation(policy.observation_dim());
    Eigen::VectorXd portable(policy.action_dim());
    Eigen::VectorXd libtorch_double(policy.action_dim());
    Eigen::VectorXd libtorch_float(policy.action_dim());
    double worst_double = 0.0;
    double worst_float = 0.0;
    for (int sample = 0; sample < 2000; ++sample) {
      const double scale = std::pow(10.0, log_scale(engine));
      for (int i = 0; i < observation.size(); ++i) observation[i] = scale * normal(engine);
      policy.ActionMeans(observation, portable);
      policy.LibtorchActionMeans(observation, libtorch_double, Policy::Precision::kDouble);
      policy.LibtorchActionMeans(observation, libtorch_float, Policy::Precision::kFloat);
      worst_double = std::max(worst_double, difference(portable, libtorch_double));
      worst_float = std::max(worst_float, difference(portable, libtorch_float));
    }
    EXPECT_LE(worst_double, 1e-6);
    std::cout << entry.path().lexically_relative(models).string() << ": largest difference " << worst_double
              << " (libtorch double), " << worst_float << " (libtorch float)\n";
  }
  EXPECT_GE(count, 17);  // 9 pendulum, 5 docking, 3 planar
}

}  // namespace
}  // namespace sloshdock::rl
