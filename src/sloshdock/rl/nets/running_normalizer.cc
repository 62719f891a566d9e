#include "sloshdock/rl/nets/running_normalizer.h"

#include <cstring>
#include <sstream>

#include "sloshdock/common/error.h"

namespace sloshdock::rl {

namespace {

constexpr double kVarianceFloor = 1e-8;

// Doubles are written as their bit patterns so that a checkpoint restores them exactly.
std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
double FromBits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

}  // namespace

RunningNormalizer::RunningNormalizer(int dim, double clip)
    : mean_(Eigen::VectorXd::Zero(dim)), variance_(Eigen::VectorXd::Ones(dim)), clip_(clip) {}

void RunningNormalizer::Update(const Eigen::Ref<const Eigen::MatrixXd>& samples) {
  SLOSHDOCK_ASSERT(samples.cols() == dim(), "normaliser sample width");
  const double n = static_cast<double>(samples.rows());
  if (n == 0) return;
  const Eigen::VectorXd batch_mean = samples.colwise().mean().transpose();
  const Eigen::VectorXd batch_variance =
      (samples.rowwise() - batch_mean.transpose()).array().square().colwise().sum().transpose() / n;
  const double total = count_ + n;
  const Eigen::VectorXd delta = batch_mean - mean_;
  // Chan et al.: M2 = M2_a + M2_b + delta^2 n_a n_b / (n_a + n_b).
  const Eigen::VectorXd m2 = variance_ * count_ + batch_variance * n +
                             delta.array().square().matrix() * (count_ * n / total);
  mean_ += delta * (n / total);
  variance_ = m2 / total;
  count_ = total;
}

void RunningNormalizer::Normalize(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  Eigen::Ref<Eigen::VectorXd> out) const {
  out = ((x - mean_).array() / (variance_.array() + kVarianceFloor).sqrt())
            .max(-clip_)
            .min(clip_)
            .matrix();
}

Eigen::VectorXd RunningNormalizer::InverseStd() const {
  return (variance_.array() + kVarianceFloor).rsqrt().matrix();
}

std::string RunningNormalizer::SaveState() const {
  std::ostringstream out;
  out << "normalizer " << dim() << ' ' << Bits(count_) << ' ' << Bits(clip_);
  for (int i = 0; i < dim(); ++i) out << ' ' << Bits(mean_[i]) << ' ' << Bits(variance_[i]);
  return out.str();
}

void RunningNormalizer::LoadState(const std::string& state) {
  std::istringstream in(state);
  std::string tag;
  int d = -1;
  std::uint64_t count = 0, clip = 0;
  in >> tag >> d >> count >> clip;
  if (in.fail() || tag != "normalizer" || d != dim()) {
    throw InputError("normaliser state is corrupt or has a different dimension (expected " +
                     std::to_string(dim()) + ")");
  }
  Eigen::VectorXd mean(d), variance(d);
  for (int i = 0; i < d; ++i) {
    std::uint64_t m = 0, v = 0;
    in >> m >> v;
    mean[i] = FromBits(m);
    variance[i] = FromBits(v);
  }
  if (in.fail()) throw InputError("normaliser state is truncated");
  mean_ = mean;
  variance_ = variance;
  count_ = FromBits(count);
  clip_ = FromBits(clip);
}

void RunningNormalizer::SetStatistics(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance,
                                      double count) {
  SLOSHDOCK_ASSERT(mean.size() == variance.size(), "normaliser statistics sizes");
  mean_ = mean;
  variance_ = variance;
  count_ = count;
}

}  // namespace sloshdock::rl
