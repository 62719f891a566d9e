// A vectorised environment: N independent copies of one task stepped together, as Gymnasium's
// vector envs with autoreset and RecordEpisodeStatistics.
//
// Copy i is seeded with DeriveSeed(seed, i) on the first Reset() and then continues its own
// random stream, so the results do not depend on the number of worker threads: copy i is always
// stepped by the same code on the same data, whichever thread runs it. With num_threads > 1 a
// persistent pool of worker threads steps contiguous blocks of copies; with 1 everything runs on
// the calling thread. Nothing allocates inside Step() except the tasks' own Reset() when a copy is
// autoreset (see task.h).
//
// Autoreset (Gymnasium 0.26+ "same-step" style): when copy i terminates or is truncated in
// Step(), its final observation is stored in final_observations().row(i) and observations().row(i)
// is replaced by the first observation of the next episode, in the same call.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sloshdock/tasks/task.h"

namespace sloshdock::tasks {

// Row-major so that each copy's observation or action is one contiguous row.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The seed of copy `index` derived from a run seed (SplitMix64 of seed and index), so that
// neighbouring seeds give unrelated streams.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index);

// One finished episode, as RecordEpisodeStatistics reports it.
struct EpisodeRecord {
  int env_index = 0;
  double episode_return = 0.0;  // undiscounted sum of rewards
  int length = 0;               // steps
  bool terminated = false;      // false: truncated
};

class VectorEnv {
 public:
  // Copies `prototype` num_envs times. Throws InputError when num_envs < 1 or num_threads < 1.
  VectorEnv(const Task& prototype, int num_envs, int num_threads, std::uint64_t seed);
  ~VectorEnv();
  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  int num_envs() const { return num_envs_; }
  int num_threads() const { return num_threads_; }
  int observation_dim() const;
  int action_dim() const;
  const Task& task(int index) const { return *tasks_[index]; }

  // Resets every copy (the first call seeds copy i with DeriveSeed(seed, i); later calls
  // continue each copy's stream) and clears the episode statistics.
  void Reset();
  // Task::SetTrainingProgress on every copy.
  void SetTrainingProgress(double progress);
  // Steps every copy with its row of `actions` (num_envs x action_dim), then autoresets the
  // copies whose episode ended. Throws InputError when the shape is wrong or an action is NaN.
  void Step(const RowMatrix& actions);

  // After Reset() or Step(): the current observation of each copy (num_envs x observation_dim).
  const RowMatrix& observations() const { return observations_; }
  // After Step(): rewards, end flags and the final observation of copies that ended.
  const Eigen::VectorXd& rewards() const { return rewards_; }
  const std::vector<char>& terminated() const { return terminated_; }
  const std::vector<char>& truncated() const { return truncated_; }
  const RowMatrix& final_observations() const { return final_observations_; }
  // Info values of the last step (num_envs x task.info_names().size()).
  const RowMatrix& infos() const { return infos_; }
  // Episodes that ended in the last Step(), in copy order.
  const std::vector<EpisodeRecord>& finished_episodes() const { return finished_episodes_; }
  // Total environment steps taken (summed over the copies) since construction or LoadState().
  std::int64_t total_steps() const { return total_steps_; }

  // The state of every copy plus the running episode statistics and observations, for exact
  // resume; LoadState() throws InputError when the string does not match this env.
  std::string SaveState() const;
  void LoadState(const std::string& state);

 private:
  class WorkerPool;
  void StepRange(int begin, int end, const RowMatrix& actions);

  int num_envs_ = 0;
  int num_threads_ = 1;
  std::uint64_t seed_ = 0;
  bool seeded_ = false;
  std::vector<std::unique_ptr<Task>> tasks_;
  RowMatrix observations_;
  RowMatrix final_observations_;
  RowMatrix infos_;
  Eigen::VectorXd rewards_;
  std::vector<char> terminated_;
  std::vector<char> truncated_;
  Eigen::VectorXd running_returns_;
  std::vector<int> running_lengths_;
  std::vector<EpisodeRecord> finished_episodes_;
  std::int64_t total_steps_ = 0;
  std::unique_ptr<WorkerPool> pool_;
};

}  // namespace sloshdock::tasks
