#include "sloshdock/rl/buffers/replay_buffer.h"

#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/rl/io/checkpoint.h"

namespace sloshdock::rl {

ReplayBuffer::ReplayBuffer(std::int64_t capacity, int observation_dim, int action_dim)
    : capacity_(capacity), observation_dim_(observation_dim), action_dim_(action_dim) {
  SLOSHDOCK_ASSERT(capacity >= 1, "replay capacity");
  observations_ = torch::zeros({capacity, observation_dim});
  actions_ = torch::zeros({capacity, action_dim});
  rewards_ = torch::zeros({capacity, 1});
  next_observations_ = torch::zeros({capacity, observation_dim});
  terminated_ = torch::zeros({capacity, 1});
}

void ReplayBuffer::Add(const double* observation, const float* action, double reward,
                       const double* next_observation, bool terminated) {
  float* s = observations_.data_ptr<float>() + next_ * observation_dim_;
  float* s_next = next_observations_.data_ptr<float>() + next_ * observation_dim_;
  for (int i = 0; i < observation_dim_; ++i) {
    s[i] = static_cast<float>(observation[i]);
    s_next[i] = static_cast<float>(next_observation[i]);
  }
  float* a = actions_.data_ptr<float>() + next_ * action_dim_;
  for (int i = 0; i < action_dim_; ++i) a[i] = action[i];
  rewards_.data_ptr<float>()[next_] = static_cast<float>(reward);
  terminated_.data_ptr<float>()[next_] = terminated ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::AddVectorStep(const tasks::RowMatrix& observations,
                                 const tasks::RowMatrix& actions, const tasks::VectorEnv& env) {
  float action[64];
  SLOSHDOCK_ASSERT(action_dim_ <= 64, "action dimension above 64");
  for (int n = 0; n < env.num_envs(); ++n) {
    const bool ended = env.terminated()[n] || env.truncated()[n];
    // The observation this action led to: the final one when the episode ended here.
    const double* next = ended ? env.final_observations().row(n).data()
                               : env.observations().row(n).data();
    for (int i = 0; i < action_dim_; ++i) action[i] = static_cast<float>(actions(n, i));
    Add(observations.row(n).data(), action, env.rewards()[n], next, env.terminated()[n] != 0);
  }
}

void ReplayBuffer::SampleIndices(Rng& rng, torch::Tensor& indices) const {
  SLOSHDOCK_ASSERT(size_ > 0, "sampling an empty replay buffer");
  std::int64_t* out = indices.data_ptr<std::int64_t>();
  const std::int64_t n = indices.numel();
  const std::uint64_t range = static_cast<std::uint64_t>(size_);
  for (std::int64_t i = 0; i < n; ++i) {
    // Lemire-free simple rejection keeps the draw unbiased.
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % range;
    std::uint64_t x = rng.NextU64();
    while (x >= limit) x = rng.NextU64();
    out[i] = static_cast<std::int64_t>(x % range);
  }
}

void ReplayBuffer::Save(CheckpointWriter& writer) const {
  writer.PutTensor("replay.observations", observations_.narrow(0, 0, size_));
  writer.PutTensor("replay.actions", actions_.narrow(0, 0, size_));
  writer.PutTensor("replay.rewards", rewards_.narrow(0, 0, size_));
  writer.PutTensor("replay.next_observations", next_observations_.narrow(0, 0, size_));
  writer.PutTensor("replay.terminated", terminated_.narrow(0, 0, size_));
  writer.PutText("replay.position", std::to_string(size_) + " " + std::to_string(next_));
}

void ReplayBuffer::Load(const CheckpointReader& reader) {
  std::int64_t size = -1, next = -1;
  {
    std::istringstream in(reader.GetText("replay.position"));
    in >> size >> next;
    if (in.fail() || size < 0 || size > capacity_ || next < 0 || next >= capacity_) {
      throw InputError("checkpoint '" + reader.path() + "': the replay buffer position does not " +
                       "fit a buffer of capacity " + std::to_string(capacity_));
    }
  }
  auto load = [&](const char* name, torch::Tensor& into, int width) {
    torch::Tensor t = reader.GetTensor(name, {size, width}, "replay buffer entries");
    into.narrow(0, 0, size).copy_(t);
  };
  load("replay.observations", observations_, observation_dim_);
  load("replay.actions", actions_, action_dim_);
  load("replay.rewards", rewards_, 1);
  load("replay.next_observations", next_observations_, observation_dim_);
  load("replay.terminated", terminated_, 1);
  size_ = size;
  next_ = next;
}

}  // namespace sloshdock::rl
