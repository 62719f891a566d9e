// SAC's replay buffer: a ring of transitions (s, a, r, s', terminated) in preallocated float
// tensors (internal to sloshdock::rl, torch).
//
// s' is the observation the action led to: for a copy whose episode ended, the vector env's
// final observation, never the reset observation that replaced it. Only `terminated` is stored:
// a truncated transition is bootstrapped like any other (gae.h, BootstrapTarget).
#pragma once

#include <torch/types.h>

#include <cstdint>

#include "sloshdock/common/rng.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl {

class CheckpointWriter;
class CheckpointReader;

class ReplayBuffer {
 public:
  ReplayBuffer() = default;
  ReplayBuffer(std::int64_t capacity, int observation_dim, int action_dim);

  std::int64_t capacity() const { return capacity_; }
  std::int64_t size() const { return size_; }

  // Appends one transition (overwriting the oldest when full). Raw (unnormalised) observations.
  void Add(const double* observation, const float* action, double reward,
           const double* next_observation, bool terminated);
  // Appends the transitions of one vector-env step: row n of `observations` and `actions`
  // led to the env's reward n and to its next observation (final_observations() for copies
  // whose episode ended), with the env's terminated flag.
  void AddVectorStep(const tasks::RowMatrix& observations, const tasks::RowMatrix& actions,
                     const tasks::VectorEnv& env);

  // Fills `indices` (a 1-D int64 tensor) with uniform draws from [0, size).
  void SampleIndices(Rng& rng, torch::Tensor& indices) const;

  const torch::Tensor& observations() const { return observations_; }
  const torch::Tensor& actions() const { return actions_; }
  const torch::Tensor& rewards() const { return rewards_; }
  const torch::Tensor& next_observations() const { return next_observations_; }
  const torch::Tensor& terminated() const { return terminated_; }

  // The stored part of the buffer, for exact resumes.
  void Save(CheckpointWriter& writer) const;
  // Throws InputError when the stored buffer does not match this buffer's dimensions.
  void Load(const CheckpointReader& reader);

 private:
  std::int64_t capacity_ = 0;
  std::int64_t size_ = 0;
  std::int64_t next_ = 0;
  int observation_dim_ = 0;
  int action_dim_ = 0;
  torch::Tensor observations_;       // [capacity, obs]
  torch::Tensor actions_;            // [capacity, act], in [-1, 1]
  torch::Tensor rewards_;            // [capacity, 1]
  torch::Tensor next_observations_;  // [capacity, obs]
  torch::Tensor terminated_;         // [capacity, 1], 0 or 1
};

}  // namespace sloshdock::rl
