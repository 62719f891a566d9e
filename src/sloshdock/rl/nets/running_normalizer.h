// Running mean and variance of a stream of vectors (observations, or the discounted return for
// reward scaling), as Stable-Baselines3's RunningMeanStd: batches are merged with the parallel
// variance formula of Chan et al., starting from a prior count of 1e-4 at mean 0, variance 1.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace sloshdock::rl {

class RunningNormalizer {
 public:
  RunningNormalizer() = default;
  // `clip` bounds the normalised values to [-clip, clip].
  RunningNormalizer(int dim, double clip);

  int dim() const { return static_cast<int>(mean_.size()); }
  double count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& variance() const { return variance_; }
  double clip() const { return clip_; }

  // Merges a batch of samples given as the rows of `samples` (rows x dim, any layout).
  void Update(const Eigen::Ref<const Eigen::MatrixXd>& samples);
  // (x - mean) / sqrt(variance + 1e-8), clipped to +-clip.
  void Normalize(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const;
  // 1 / sqrt(variance + 1e-8): the factor that standardises (used for reward scaling).
  Eigen::VectorXd InverseStd() const;

  // Exact text form for checkpoints; LoadState throws InputError on a mismatch.
  std::string SaveState() const;
  void LoadState(const std::string& state);
  // Restores statistics directly (policy files).
  void SetStatistics(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance, double count);

 private:
  Eigen::VectorXd mean_;
  Eigen::VectorXd variance_;
  double count_ = 1e-4;
  double clip_ = 10.0;
};

}  // namespace sloshdock::rl
