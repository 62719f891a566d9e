// The action distributions: the squashed Gaussian's density of a = tanh(u) integrated over
// a in (-1, 1) (total mass 1, CDF equal to the Gaussian CDF at atanh(c)), the tanh log-det in
// its overflow-free form, the Gaussian log-density and entropy against closed forms and a
// Monte Carlo estimate.
#include "sloshdock/rl/nets/gaussian_policy.h"

#include <gtest/gtest.h>
#include <torch/types.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sloshdock/common/rng.h"

namespace sloshdock::rl {
namespace {

const auto kDouble = torch::dtype(torch::kDouble);

// Density of a = tanh(u), u ~ N(mean, std), at the points `a` (1-D), from the library.
torch::Tensor SquashedDensity(const torch::Tensor& a, double mean, double std) {
  const torch::Tensor u = torch::atanh(a).unsqueeze(1);
  return torch::exp(SquashedGaussianLogProb(u, torch::full({1, 1}, mean, kDouble),
                                            torch::full({1, 1}, std, kDouble)));
}

// Composite Simpson rule of the density over [lo, hi] in a. The density varies on the scale of
// the distance to +-1 (it is N(atanh a) / (1 - a^2)), so the panels are graded: breakpoints
// at 0 and at +-(1 - 10^-k), k = 1..6, each panel with 2000 intervals (h / distance <= 5e-3,
// Simpson's relative error ~ (h / distance)^4 ~ 1e-9).
double IntegrateDensity(double lo, double hi, double mean, double std) {
  std::vector<double> breaks = {lo, hi, 0.0};
  for (int k = 1; k <= 6; ++k) {
    breaks.push_back(1.0 - std::pow(10.0, -k));
    breaks.push_back(-1.0 + std::pow(10.0, -k));
  }
  std::sort(breaks.begin(), breaks.end());
  double total = 0.0;
  const int intervals = 2000;
  for (std::size_t p = 0; p + 1 < breaks.size(); ++p) {
    const double a0 = std::max(lo, breaks[p]);
    const double a1 = std::min(hi, breaks[p + 1]);
    if (a1 <= a0) continue;
    const torch::Tensor a = torch::linspace(a0, a1, intervals + 1, kDouble);
    const torch::Tensor f = SquashedDensity(a, mean, std);
    // Simpson weights 1, 4, 2, 4, ..., 2, 4, 1.
    torch::Tensor w = torch::full({intervals + 1}, 2.0, kDouble);
    w.slice(0, 1, intervals, 2).fill_(4.0);
    w[0] = 1.0;
    w[intervals] = 1.0;
    total += (a1 - a0) / intervals / 3.0 * (w * f).sum().item<double>();
  }
  return total;
}

// Standard normal CDF.
double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

struct Case {
  double mean;
  double std;
};
const Case kCases[] = {{0.0, 1.0}, {2.0, 0.5}, {-0.3, 1.5}, {0.5, 0.2}, {-1.0, 0.8}};

TEST(SquashedGaussianTest, DensityOfTheSquashedActionIntegratesToOne) {
  const double lo = -1.0 + 1e-6, hi = 1.0 - 1e-6;
  for (const Case& c : kCases) {
    const double mass = IntegrateDensity(lo, hi, c.mean, c.std);
    // The Gaussian mass of u beyond atanh(1 - 1e-6) = 7.25 is below 2e-6 for these cases,
    // and the quadrature error ~1e-9: 1e-4 (the brief's bound) leaves a wide margin, and a
    // missing or doubled Jacobian changes the mass by order 1.
    EXPECT_NEAR(mass, 1.0, 1e-4) << "mean " << c.mean << " std " << c.std;
    // Tighter: exactly the Gaussian mass between the truncation points (quadrature error only).
    const double exact = Phi((std::atanh(hi) - c.mean) / c.std) -
                         Phi((std::atanh(lo) - c.mean) / c.std);
    EXPECT_NEAR(mass, exact, 1e-7) << "mean " << c.mean << " std " << c.std;
  }
}

TEST(SquashedGaussianTest, CdfFromTheIntegralEqualsTheGaussianCdfAtAtanh) {
  const double lo = -1.0 + 1e-6;
  for (const Case& c : kCases) {
    for (double cut : {-0.9, -0.5, 0.0, 0.3, 0.95, 0.999}) {
      const double integral = IntegrateDensity(lo, cut, c.mean, c.std);
      const double expected = Phi((std::atanh(cut) - c.mean) / c.std) -
                              Phi((std::atanh(lo) - c.mean) / c.std);
      EXPECT_NEAR(integral, expected, 1e-7)
          << "mean " << c.mean << " std " << c.std << " c " << cut;
    }
  }
}

TEST(SquashedGaussianTest, TwoDimensionalLogDensityIsTheSumOfThePerDimensionOnes) {
  Rng rng(3);
  const torch::Tensor mean = torch::tensor({0.4, -1.1}, kDouble).unsqueeze(0);
  const torch::Tensor std = torch::tensor({0.7, 1.3}, kDouble).unsqueeze(0);
  torch::Tensor u = torch::empty({50, 2}, kDouble);
  for (int i = 0; i < 50; ++i) {
    u[i][0] = rng.Normal(0.0, 2.0);
    u[i][1] = rng.Normal(0.0, 2.0);
  }
  const torch::Tensor joint = SquashedGaussianLogProb(u, mean, std);
  ASSERT_EQ(joint.sizes(), torch::IntArrayRef({50}));
  const torch::Tensor sum =
      SquashedGaussianLogProb(u.slice(1, 0, 1), mean.slice(1, 0, 1), std.slice(1, 0, 1)) +
      SquashedGaussianLogProb(u.slice(1, 1, 2), mean.slice(1, 1, 2), std.slice(1, 1, 2));
  EXPECT_TRUE(torch::allclose(joint, sum, /*rtol=*/0.0, /*atol=*/1e-12));
}

TEST(SquashedGaussianTest, IsTheGaussianLogDensityMinusTheLogDet) {
  const torch::Tensor u = torch::tensor({{0.3, -2.0}, {1.5, 0.1}}, kDouble);
  const torch::Tensor mean = torch::tensor({{0.0, -1.0}}, kDouble);
  const torch::Tensor std = torch::tensor({{0.5, 2.0}}, kDouble);
  const torch::Tensor expected = GaussianLogProb(u, mean, std) - TanhLogDetJacobian(u);
  EXPECT_TRUE(torch::allclose(SquashedGaussianLogProb(u, mean, std), expected, 0.0, 1e-12));
}

TEST(TanhLogDetJacobianTest, MatchesTheNaiveFormForModerateU) {
  // log(1 - tanh(u)^2) loses relative accuracy as tanh(u) -> 1; for |u| <= 5 in double the
  // naive form is still good to ~1e-12.
  const torch::Tensor u = torch::linspace(-5.0, 5.0, 101, kDouble).unsqueeze(1);
  const torch::Tensor naive = torch::log(1.0 - torch::tanh(u).pow(2)).squeeze(1);
  EXPECT_TRUE(torch::allclose(TanhLogDetJacobian(u), naive, 0.0, 1e-9));
}

TEST(TanhLogDetJacobianTest, StaysFiniteAtLargeU) {
  // 1 - tanh(u)^2 = 4 / (e^u + e^-u)^2, so log = log 4 - 2|u| - 2 log(1 + e^(-2|u|)):
  // log 4 - 100 at |u| = 50, where the naive form gives log(0) = -inf.
  for (auto dtype : {torch::kFloat, torch::kDouble}) {
    const torch::Tensor u = torch::tensor({{50.0}, {-50.0}}, torch::dtype(dtype));
    const torch::Tensor value = TanhLogDetJacobian(u).to(torch::kDouble);
    for (int i = 0; i < 2; ++i) {
      const double v = value[i].item<double>();
      EXPECT_TRUE(std::isfinite(v));
      // float: relative rounding 1e-7 of terms of size 100.
      EXPECT_NEAR(v, std::log(4.0) - 100.0, dtype == torch::kFloat ? 1e-4 : 1e-10);
    }
  }
  EXPECT_TRUE(std::isinf(std::log(1.0 - std::pow(std::tanh(50.0), 2))));
}

TEST(GaussianLogProbTest, MatchesTheClosedForm) {
  const torch::Tensor u = torch::tensor({{0.3, -2.0, 1.0}}, kDouble);
  const torch::Tensor mean = torch::tensor({{0.0, -1.0, 1.0}}, kDouble);
  const torch::Tensor std = torch::tensor({{0.5, 2.0, 0.1}}, kDouble);
  double expected = 0.0;
  const double us[] = {0.3, -2.0, 1.0}, ms[] = {0.0, -1.0, 1.0}, ss[] = {0.5, 2.0, 0.1};
  for (int i = 0; i < 3; ++i) {
    const double z = (us[i] - ms[i]) / ss[i];
    expected += -0.5 * z * z - std::log(ss[i]) - 0.5 * std::log(2.0 * M_PI);
  }
  EXPECT_NEAR(GaussianLogProb(u, mean, std).item<double>(), expected, 1e-12);
}

TEST(GaussianEntropyTest, MatchesTheClosedFormAndAMonteCarloEstimate) {
  const std::vector<double> log_std = {-0.5, 0.0, 0.8};
  const double closed = (-0.5 + 0.0 + 0.8) + 1.5 * std::log(2.0 * M_PI * M_E);
  const torch::Tensor entropy = GaussianEntropy(torch::tensor(log_std, kDouble));
  EXPECT_NEAR(entropy.item<double>(), closed, 1e-12);

  // Monte Carlo: H = -E[log N(u)]. -log N(u) has standard deviation sqrt(d / 2) = 1.22 for
  // d = 3, so with 200000 samples the standard error is 2.7e-3; 0.015 is 5.5 standard errors.
  const int samples = 200000;
  const torch::Tensor mean = torch::tensor({{1.0, -2.0, 0.5}}, kDouble);
  const torch::Tensor std = torch::exp(torch::tensor(log_std, kDouble)).unsqueeze(0);
  torch::Tensor u = torch::empty({samples, 3}, kDouble);
  Rng rng(42);
  double* p = u.data_ptr<double>();
  for (int i = 0; i < samples * 3; ++i) p[i] = rng.Normal();
  u = mean + std * u;
  const double estimate = -GaussianLogProb(u, mean, std).mean().item<double>();
  EXPECT_NEAR(estimate, closed, 0.015);
}

TEST(SoftplusStdTest, IsSoftplusPlusTheFloor) {
  const torch::Tensor raw = torch::tensor({-30.0, 0.0, 3.0}, kDouble);
  const torch::Tensor std = SoftplusStd(raw, 1e-4);
  EXPECT_NEAR(std[0].item<double>(), std::log1p(std::exp(-30.0)) + 1e-4, 1e-15);
  EXPECT_NEAR(std[1].item<double>(), std::log(2.0) + 1e-4, 1e-15);
  EXPECT_NEAR(std[2].item<double>(), std::log1p(std::exp(3.0)) + 1e-4, 1e-12);
  EXPECT_GT(std.min().item<double>(), 0.0);
}

}  // namespace
}  // namespace sloshdock::rl
