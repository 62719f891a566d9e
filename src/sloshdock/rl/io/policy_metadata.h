// The description of an exported policy as rl::Policy::Load reads it from policy.pt: the "meta"
// JSON text (actor shape, activation, squashing, action bounds) and the observation
// normaliser's state text. Torch-free (the tensor of weights is read by checkpoint.h), so that
// the torch-less fuzz build (fuzz/fuzz_policy_metadata.cc) parses exactly what Load parses.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sloshdock/rl/nets/activation.h"
#include "sloshdock/rl/nets/running_normalizer.h"

namespace sloshdock::rl {

struct PolicyMetadata {
  std::string algorithm;          // "ppo" or "sac"
  std::string task;               // the task it was trained on
  int ensemble = 1;               // networks in the actor's stack (a policy has one)
  int input_dim = 0;              // observation size
  std::vector<int> hidden;        // hidden-layer widths
  int output_dim = 0;             // the first action_dim outputs are the Gaussian means
  Activation activation = Activation::kTanh;
  std::string squash = "clip";    // "clip" or "tanh"
  Eigen::VectorXd action_low;     // task action bounds: [-1, 1] maps onto [low, high]
  Eigen::VectorXd action_high;
  bool normalize_observations = false;
  RunningNormalizer normalizer;   // input_dim wide; used when normalize_observations

  // {input_dim, hidden..., output_dim}.
  std::vector<int> Widths() const;
};

// Parses and checks the two texts of the policy file `path` (named in messages). Throws
// InputError when the JSON is not valid or lacks a field, when a field has the wrong type, when
// the actor is invalid (not one network, a width that is not a whole number in
// [1, MlpEvaluator::kMaxWidth], fewer outputs than actions, action bounds of different sizes, an
// unknown squashing or activation) or when the normaliser's state is corrupt or of another width.
PolicyMetadata ReadPolicyMetadata(const std::string& meta_json, const std::string& normalizer_state,
                                  const std::string& path);

}  // namespace sloshdock::rl
