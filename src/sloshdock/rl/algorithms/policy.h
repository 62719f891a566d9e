// A trained policy loaded from an exported file (policy.pt), usable without the training code:
// the file holds the actor's definition (layer widths, activation, squashing), its weights,
// the observation normaliser and the task's action bounds.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sloshdock/tasks/task.h"

namespace sloshdock::rl {

class Policy {
 public:
  // Throws InputError when the file is missing, truncated, corrupt or not a sloshdock policy.
  static Policy Load(const std::string& path);
  ~Policy();
  Policy(Policy&&) noexcept;
  Policy& operator=(Policy&&) noexcept;

  std::string algorithm() const;  // "ppo" or "sac"
  std::string task_name() const;  // the task it was trained on
  int observation_dim() const;
  int action_dim() const;

  // The deterministic action (the mean, squashed to [-1, 1], scaled to the task's action
  // bounds) for one raw observation. Computed by rl::MlpEvaluator and common/portable_math.h,
  // so the same observation gives the same bits on every x86-64 processor; no allocation,
  // safe to call from several threads.
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation,
           Eigen::Ref<Eigen::VectorXd> action) const;

  // The network's mean outputs (before squashing and scaling) for one raw observation, on the
  // same portable path as Act.
  void ActionMeans(const Eigen::Ref<const Eigen::VectorXd>& observation,
                   Eigen::Ref<Eigen::VectorXd> means) const;
  // The same means from libtorch's forward of the same weights, kept to check and time the
  // portable path against: in float (what training computes) or in double (the portable
  // path's precision, so that the two agree to rounding). Its last bits depend on the
  // processor (OpenBLAS picks its kernels at run time).
  enum class Precision { kFloat, kDouble };
  void LibtorchActionMeans(const Eigen::Ref<const Eigen::VectorXd>& observation,
                           Eigen::Ref<Eigen::VectorXd> means, Precision precision = Precision::kFloat) const;

  struct Impl;

 private:
  explicit Policy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct EvaluationResult {
  std::vector<double> returns;   // one per episode, in episode order
  std::vector<int> lengths;
  double mean = 0.0;
  double std = 0.0;              // population standard deviation
  double min = 0.0;
  double max = 0.0;
};

// Runs `episodes` deterministic episodes of `policy` on copies of `prototype`; episode k is
// reset with seed DeriveSeed(seed, k). Throws InputError when the policy's dimensions do not
// match the task.
EvaluationResult EvaluatePolicy(const Policy& policy, const tasks::Task& prototype, int episodes,
                                std::uint64_t seed);

}  // namespace sloshdock::rl
