// The running mean/variance: merged batches against a direct computation over the
// concatenation including the prior (count 1e-4 at mean 0, variance 1), clipping, and the
// exact save/restore with its errors.
#include "sloshdock/rl/nets/running_normalizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"

namespace sloshdock::rl {
namespace {

Eigen::MatrixXd RandomSamples(Rng& rng, int rows, int cols, double offset, double scale) {
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = offset * (j + 1) + scale * rng.Normal();
  }
  return m;
}

TEST(RunningNormalizerTest, MergedBatchesEqualTheStatisticsOfTheConcatenationWithThePrior) {
  Rng rng(1);
  const int dim = 3;
  RunningNormalizer normalizer(dim, 10.0);
  EXPECT_DOUBLE_EQ(normalizer.count(), 1e-4);
  const Eigen::MatrixXd a = RandomSamples(rng, 5, dim, 2.0, 1.5);
  const Eigen::MatrixXd b = RandomSamples(rng, 40, dim, -1.0, 0.3);
  const Eigen::MatrixXd c = RandomSamples(rng, 1, dim, 4.0, 1.0);
  normalizer.Update(a);
  normalizer.Update(b);
  normalizer.Update(c);

  Eigen::MatrixXd all(46, dim);
  all << a, b, c;
  // Direct: the prior is a pseudo-sample of weight c0 with mean 0 and variance 1, so
  //   mean = sum(x) / (c0 + n),  var = (c0 (1 + (0 - mean)^2) + sum (x - mean)^2) / (c0 + n).
  const double c0 = 1e-4;
  const double total = c0 + 46.0;
  ASSERT_DOUBLE_EQ(normalizer.count(), total);
  for (int j = 0; j < dim; ++j) {
    const double mean = all.col(j).sum() / total;
    const double m2 = c0 * (1.0 + mean * mean) + (all.col(j).array() - mean).square().sum();
    const double variance = m2 / total;
    // Different summation orders in double: relative 1e-12.
    EXPECT_NEAR(normalizer.mean()[j], mean, 1e-12 * std::max(1.0, std::abs(mean))) << j;
    EXPECT_NEAR(normalizer.variance()[j], variance, 1e-12 * variance) << j;
  }
}

TEST(RunningNormalizerTest, PriorDominatesNothingAfterOneLargeBatch) {
  // With a prior weight of 1e-4 the statistics after 1000 samples are those of the samples to
  // about 1e-7: the mean of constant samples 5 is 5 * 1000 / (1000 + 1e-4).
  RunningNormalizer normalizer(1, 10.0);
  normalizer.Update(Eigen::MatrixXd::Constant(1000, 1, 5.0));
  EXPECT_NEAR(normalizer.mean()[0], 5.0 * 1000.0 / (1000.0 + 1e-4), 1e-12);
  EXPECT_LT(normalizer.variance()[0], 1e-5);
}

TEST(RunningNormalizerTest, NormalizeStandardisesAndClips) {
  RunningNormalizer normalizer(2, 2.0);
  normalizer.SetStatistics(Eigen::Vector2d(1.0, -3.0), Eigen::Vector2d(4.0, 0.25), 100.0);
  Eigen::VectorXd out(2);
  normalizer.Normalize(Eigen::Vector2d(2.0, -3.2), out);
  // (2 - 1) / sqrt(4 + 1e-8) and (-3.2 + 3) / sqrt(0.25 + 1e-8).
  EXPECT_NEAR(out[0], 0.5, 1e-8);
  EXPECT_NEAR(out[1], -0.4, 1e-7);
  normalizer.Normalize(Eigen::Vector2d(100.0, -100.0), out);
  EXPECT_EQ(out[0], 2.0);
  EXPECT_EQ(out[1], -2.0);
  const Eigen::VectorXd inverse_std = normalizer.InverseStd();
  EXPECT_NEAR(inverse_std[0], 0.5, 1e-8);
  EXPECT_NEAR(inverse_std[1], 2.0, 1e-7);
}

TEST(RunningNormalizerTest, SaveAndLoadStateRoundTripExactly) {
  Rng rng(2);
  RunningNormalizer original(4, 7.5);
  original.Update(RandomSamples(rng, 13, 4, 0.37, 2.1));
  original.Update(RandomSamples(rng, 3, 4, -1.1, 0.01));
  RunningNormalizer restored(4, 10.0);
  restored.LoadState(original.SaveState());
  EXPECT_EQ(restored.count(), original.count());
  EXPECT_EQ(restored.clip(), 7.5);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(restored.mean()[j], original.mean()[j]);
    EXPECT_EQ(restored.variance()[j], original.variance()[j]);
  }
  EXPECT_EQ(restored.SaveState(), original.SaveState());
}

TEST(RunningNormalizerTest, LoadStateOfAnotherDimensionOrGarbageThrows) {
  RunningNormalizer three(3, 10.0);
  three.Update(Eigen::MatrixXd::Ones(2, 3));
  const std::string state = three.SaveState();
  RunningNormalizer two(2, 10.0);
  EXPECT_THROW(two.LoadState(state), InputError);
  EXPECT_THROW(two.LoadState("garbage"), InputError);
  EXPECT_THROW(two.LoadState(""), InputError);
  RunningNormalizer other_three(3, 10.0);
  EXPECT_THROW(other_three.LoadState(state.substr(0, state.size() / 2)), InputError);
  // A failed load leaves the statistics untouched.
  EXPECT_TRUE(other_three.mean() == Eigen::VectorXd::Zero(3));
  EXPECT_TRUE(other_three.variance() == Eigen::VectorXd::Ones(3));
}

}  // namespace
}  // namespace sloshdock::rl
