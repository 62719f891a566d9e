// Writing the policy file that rl::Policy loads (internal to sloshdock::rl, torch).
#pragma once

#include <torch/types.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "sloshdock/common/portable_math.h"
#include "sloshdock/rl/nets/linear_stack.h"
#include "sloshdock/rl/nets/running_normalizer.h"

namespace sloshdock::rl {

// Everything needed to act without the training code.
struct PolicyDescription {
  std::string algorithm;          // "ppo" or "sac"
  std::string task;               // task name
  LinearStackSpec actor;          // the first action_dim outputs are the Gaussian means
  std::string squash = "clip";    // "clip" (PPO's default) or "tanh"
  Eigen::VectorXd action_low;     // task action bounds: [-1, 1] maps onto [low, high]
  Eigen::VectorXd action_high;
  bool normalize_observations = false;
  RunningNormalizer normalizer;   // used when normalize_observations
};

// Writes the policy file atomically.
void ExportPolicy(const std::string& path, const PolicyDescription& description,
                  const torch::Tensor& actor_parameters);

// Maps a Gaussian sample (or mean) u into [-1, 1]: tanh(u), or u clipped.
inline double SquashAction(double u, bool tanh_squash) {
  return tanh_squash ? portable::Tanh(u) : std::clamp(u, -1.0, 1.0);
}

// Maps a squashed action in [-1, 1] to the task's bounds.
inline double ScaleAction(double squashed, double low, double high) {
  return low + 0.5 * (squashed + 1.0) * (high - low);
}

// The inverse: an action in the task's bounds to [-1, 1] (unclipped; the guide actions of MPC
// guidance, Task::guide_action_offset).
inline double UnscaleAction(double action, double low, double high) {
  return (action - 0.5 * (low + high)) * 2.0 / (high - low);
}

}  // namespace sloshdock::rl
