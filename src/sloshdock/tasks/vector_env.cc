#include "sloshdock/tasks/vector_env.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "sloshdock/common/error.h"

namespace sloshdock::tasks {

// SplitMix64 (Steele, Lea and Flood 2014): the state for copy `index` is
// seed + golden_gamma * (index + 1), i.e. the (index + 1)-th state of a SplitMix64 stream
// started at `seed`, followed by its output mix. DeriveSeed(seed, i) is therefore the i-th
// output of SplitMix64 seeded with `seed`.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A persistent pool: block 0 of the copies runs on the calling thread, blocks 1..n-1 each on
// their own worker thread. Run() publishes the actions and a new generation number, steps
// block 0, waits until every worker has finished its block, then rethrows the first exception
// (in block order) that any block raised.
class VectorEnv::WorkerPool {
 public:
  WorkerPool(VectorEnv* env, int num_blocks) : env_(env), errors_(num_blocks) {
    // Fixed contiguous blocks: block b holds copies [b N / n, (b + 1) N / n).
    const int n = env_->num_envs_;
    for (int b = 0; b <= num_blocks; ++b) {
      bounds_.push_back(static_cast<int>(static_cast<std::int64_t>(b) * n / num_blocks));
    }
    for (int b = 1; b < num_blocks; ++b) workers_.emplace_back([this, b] { WorkerLoop(b); });
  }

  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (std::thread& worker : workers_) worker.join();
  }

  void Run(const RowMatrix& actions) {
    // Start the workers on this generation.
    {
      std::lock_guard<std::mutex> lock(mutex_);
      actions_ = &actions;
      pending_ = static_cast<int>(workers_.size());
      ++generation_;
    }
    start_.notify_all();

    // Block 0 on the calling thread, then wait for the others.
    RunBlock(0, actions);
    {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return pending_ == 0; });
      actions_ = nullptr;
    }

    // Rethrow the first failure, after clearing them all so the pool stays usable.
    std::exception_ptr first;
    for (std::exception_ptr& error : errors_) {
      if (error && !first) first = error;
      error = nullptr;
    }
    if (first) std::rethrow_exception(first);
  }

 private:
  void RunBlock(int block, const RowMatrix& actions) {
    try {
      env_->StepRange(bounds_[block], bounds_[block + 1], actions);
    } catch (...) {
      errors_[block] = std::current_exception();
    }
  }

  void WorkerLoop(int block) {
    std::uint64_t seen = 0;
    for (;;) {
      // Wait for a new generation (or the stop signal).
      const RowMatrix* actions = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        actions = actions_;
      }

      // Step this block, then report completion.
      RunBlock(block, *actions);
      bool last = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        last = --pending_ == 0;
      }
      if (last) done_.notify_one();
    }
  }

  VectorEnv* env_;
  std::vector<int> bounds_;
  std::vector<std::exception_ptr> errors_;  // one slot per block, written only by its thread
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  const RowMatrix* actions_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

VectorEnv::VectorEnv(const Task& prototype, int num_envs, int num_threads, std::uint64_t seed)
    : num_envs_(num_envs), num_threads_(num_threads), seed_(seed) {
  if (num_envs < 1) ThrowOutOfRange("vector_env.num_envs", num_envs, ">= 1");
  if (num_threads < 1) ThrowOutOfRange("vector_env.num_threads", num_threads, ">= 1");

  // The copies and every per-step buffer, allocated once here.
  tasks_.reserve(num_envs);
  for (int i = 0; i < num_envs; ++i) tasks_.push_back(prototype.Clone());
  const int obs_dim = prototype.observation_space().dim();
  const int info_dim = static_cast<int>(prototype.info_names().size());
  observations_ = RowMatrix::Zero(num_envs, obs_dim);
  final_observations_ = RowMatrix::Zero(num_envs, obs_dim);
  infos_ = RowMatrix::Zero(num_envs, info_dim);
  rewards_ = Eigen::VectorXd::Zero(num_envs);
  terminated_.assign(num_envs, 0);
  truncated_.assign(num_envs, 0);
  running_returns_ = Eigen::VectorXd::Zero(num_envs);
  running_lengths_.assign(num_envs, 0);
  finished_episodes_.reserve(num_envs);

  // Workers only when there is more than one block; never more blocks than copies.
  const int num_blocks = std::min(num_threads, num_envs);
  if (num_blocks > 1) pool_ = std::make_unique<WorkerPool>(this, num_blocks);
}

VectorEnv::~VectorEnv() = default;

int VectorEnv::observation_dim() const { return static_cast<int>(observations_.cols()); }

void VectorEnv::SetTrainingProgress(double progress) {
  for (auto& task : tasks_) task->SetTrainingProgress(progress);
}

int VectorEnv::action_dim() const { return tasks_[0]->action_space().dim(); }

void VectorEnv::Reset() {
  // The first reset seeds each copy from the run seed; later ones continue each stream.
  for (int i = 0; i < num_envs_; ++i) {
    std::optional<std::uint64_t> seed;
    if (!seeded_) seed = DeriveSeed(seed_, static_cast<std::uint64_t>(i));
    tasks_[i]->Reset(seed, observations_.row(i).transpose());
  }
  seeded_ = true;

  // Clear the per-step outputs and the episode statistics.
  final_observations_.setZero();
  infos_.setZero();
  rewards_.setZero();
  std::fill(terminated_.begin(), terminated_.end(), 0);
  std::fill(truncated_.begin(), truncated_.end(), 0);
  running_returns_.setZero();
  std::fill(running_lengths_.begin(), running_lengths_.end(), 0);
  finished_episodes_.clear();
}

void VectorEnv::Step(const RowMatrix& actions) {
  SLOSHDOCK_ASSERT(seeded_, "VectorEnv::Step() called before Reset()");

  // Validate the whole batch before touching any copy.
  const int action_dim = this->action_dim();
  if (actions.rows() != num_envs_ || actions.cols() != action_dim) {
    throw InputError("actions have shape " + std::to_string(actions.rows()) + " x " +
                     std::to_string(actions.cols()) + "; expected num_envs x action_dim = " +
                     std::to_string(num_envs_) + " x " + std::to_string(action_dim));
  }
  for (int i = 0; i < num_envs_; ++i) {
    for (int j = 0; j < action_dim; ++j) {
      if (std::isnan(actions(i, j))) {
        throw InputError("actions row " + std::to_string(i) + " column " + std::to_string(j) +
                         " is NaN");
      }
    }
  }

  // Step every copy (in blocks on the pool, or all here), remembering a task's exception.
  std::exception_ptr failure;
  try {
    if (pool_) {
      pool_->Run(actions);
    } else {
      StepRange(0, num_envs_, actions);
    }
  } catch (...) {
    failure = std::current_exception();
  }

  // Gather the finished episodes in copy order and restart their statistics; this runs even
  // after a failure so that the statistics stay consistent with the copies that did step.
  finished_episodes_.clear();
  for (int i = 0; i < num_envs_; ++i) {
    if (!terminated_[i] && !truncated_[i]) continue;
    EpisodeRecord record;
    record.env_index = i;
    record.episode_return = running_returns_[i];
    record.length = running_lengths_[i];
    record.terminated = terminated_[i] != 0;
    finished_episodes_.push_back(record);
    running_returns_[i] = 0.0;
    running_lengths_[i] = 0;
  }
  if (failure) std::rethrow_exception(failure);
  total_steps_ += num_envs_;
}

void VectorEnv::StepRange(int begin, int end, const RowMatrix& actions) {
  // Clear the block's end flags first, so that a failure part-way leaves no stale flags.
  for (int i = begin; i < end; ++i) terminated_[i] = truncated_[i] = 0;

  for (int i = begin; i < end; ++i) {
    // One step of copy i, written into its rows; the statistics accumulate.
    Task& task = *tasks_[i];
    const StepOutcome outcome = task.Step(
        actions.row(i).transpose(), observations_.row(i).transpose(), infos_.row(i).transpose());
    rewards_[i] = outcome.reward;
    terminated_[i] = outcome.terminated ? 1 : 0;
    truncated_[i] = outcome.truncated ? 1 : 0;
    running_returns_[i] += outcome.reward;
    ++running_lengths_[i];

    // Autoreset: keep the final observation, start the next episode in the same call.
    if (outcome.terminated || outcome.truncated) {
      final_observations_.row(i) = observations_.row(i);
      task.Reset(std::nullopt, observations_.row(i).transpose());
    }
  }
}

namespace {

constexpr char kStateTag[] = "sloshdock-vector-env-v1";

// Appends plain values and length-prefixed byte strings to a binary state string (native byte
// order: a state is read back on the machine type that wrote it).
class StateWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void PutString(const std::string& text) {
    Put<std::uint64_t>(text.size());
    out_ += text;
  }
  void PutDoubles(const double* values, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) Put(values[k]);
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

[[noreturn]] void ThrowCorrupt(const std::string& what) {
  throw InputError("vector env state is corrupt or does not match this env (" + what + ")");
}

// Reads back what StateWriter wrote; every read checks that the bytes are there.
class StateReader {
 public:
  explicit StateReader(const std::string& data) : data_(data) {}
  template <typename T>
  T Get(const char* what) {
    if (data_.size() - pos_ < sizeof(T)) ThrowCorrupt(std::string("truncated at ") + what);
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string GetString(const char* what) {
    const auto size = Get<std::uint64_t>(what);
    if (data_.size() - pos_ < size) ThrowCorrupt(std::string("truncated at ") + what);
    std::string text = data_.substr(pos_, size);
    pos_ += size;
    return text;
  }
  void GetDoubles(double* values, std::size_t count, const char* what) {
    for (std::size_t k = 0; k < count; ++k) values[k] = Get<double>(what);
  }
  bool AtEnd() const { return pos_ == data_.size(); }

 private:
  const std::string& data_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string VectorEnv::SaveState() const {
  // Header (tag, sizes), then each copy's own state, then the env's buffers and counters.
  StateWriter writer;
  writer.PutString(kStateTag);
  writer.Put<std::int64_t>(num_envs_);
  writer.Put<std::int64_t>(observations_.cols());
  for (const std::unique_ptr<Task>& task : tasks_) writer.PutString(task->SaveState());
  writer.PutDoubles(observations_.data(), static_cast<std::size_t>(observations_.size()));
  writer.PutDoubles(running_returns_.data(), static_cast<std::size_t>(running_returns_.size()));
  for (int length : running_lengths_) writer.Put<std::int32_t>(length);
  writer.Put<std::int64_t>(total_steps_);
  writer.Put<std::uint8_t>(seeded_ ? 1 : 0);
  return writer.Take();
}

void VectorEnv::LoadState(const std::string& state) {
  // Header: the tag and the sizes must match this env.
  StateReader reader(state);
  if (reader.GetString("tag") != kStateTag) ThrowCorrupt("wrong tag");
  const auto num_envs = reader.Get<std::int64_t>("num_envs");
  if (num_envs != num_envs_) {
    ThrowCorrupt("it has " + std::to_string(num_envs) + " copies, this env has " +
                 std::to_string(num_envs_));
  }
  const auto obs_dim = reader.Get<std::int64_t>("observation_dim");
  if (obs_dim != observations_.cols()) {
    ThrowCorrupt("observation dimension " + std::to_string(obs_dim) + ", this env has " +
                 std::to_string(observations_.cols()));
  }

  // The copies are restored into clones, so that a failure leaves this env unchanged.
  std::vector<std::unique_ptr<Task>> tasks;
  tasks.reserve(num_envs_);
  for (int i = 0; i < num_envs_; ++i) {
    std::unique_ptr<Task> task = tasks_[i]->Clone();
    task->LoadState(reader.GetString("task state"));
    tasks.push_back(std::move(task));
  }
  RowMatrix observations(observations_.rows(), observations_.cols());
  reader.GetDoubles(observations.data(), static_cast<std::size_t>(observations.size()),
                    "observations");
  Eigen::VectorXd running_returns(num_envs_);
  reader.GetDoubles(running_returns.data(), static_cast<std::size_t>(num_envs_), "running returns");
  std::vector<int> running_lengths(num_envs_);
  for (int& length : running_lengths) {
    length = reader.Get<std::int32_t>("running lengths");
    if (length < 0) ThrowCorrupt("negative episode length");
  }
  const auto total_steps = reader.Get<std::int64_t>("total steps");
  const auto seeded = reader.Get<std::uint8_t>("seeded flag");
  if (total_steps < 0 || seeded > 1) ThrowCorrupt("bad counters");
  if (!reader.AtEnd()) ThrowCorrupt("trailing bytes");

  // Commit, and clear the outputs of the last step (they are not part of the state).
  tasks_ = std::move(tasks);
  observations_ = observations;
  running_returns_ = running_returns;
  running_lengths_ = running_lengths;
  total_steps_ = total_steps;
  seeded_ = seeded == 1;
  final_observations_.setZero();
  infos_.setZero();
  rewards_.setZero();
  std::fill(terminated_.begin(), terminated_.end(), 0);
  std::fill(truncated_.begin(), truncated_.end(), 0);
  finished_episodes_.clear();
}

}  // namespace sloshdock::tasks
