// Helpers of the training smoke tests (ppo_train_test.cc, sac_train_test.cc): a fresh run
// folder per test, progress.csv as numbers, and the actor tensor of a policy file.
#pragma once

#include <gtest/gtest.h>
#include <torch/types.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sloshdock/rl/io/checkpoint.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/pendulum_task.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl::train_test {

namespace fs = std::filesystem;

// A run folder under the temp directory, unique per process and test, removed afterwards.
class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("sloshdock_train_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string Folder(const std::string& name) const { return (root_ / name).string(); }

  fs::path root_;
};

// Small, fast runs of the training tests: 32-32 networks and a high learning rate on Pendulum.
inline PpoArgs SmallPpoArgs() {
  PpoArgs args;
  args.num_envs = 2;
  args.num_threads = 1;
  args.rollout_steps = 128;
  args.total_steps = 2048;  // 8 iterations of 256 steps
  args.minibatch_size = 64;
  args.update_epochs = 2;
  args.learning_rate = 1e-3;
  args.actor_hidden = {32, 32};
  args.critic_hidden = {32, 32};
  args.checkpoint_every = 1;
  args.final_eval_episodes = 2;
  return args;
}

inline SacArgs SmallSacArgs() {
  SacArgs args;
  args.total_steps = 600;
  args.learning_starts = 200;
  args.batch_size = 64;
  args.log_every = 100;
  args.checkpoint_every = 300;
  args.final_eval_episodes = 2;
  args.actor_lr = 1e-3;
  args.critic_lr = 1e-3;
  args.alpha_lr = 1e-3;
  args.actor_hidden = {32, 32};
  args.critic_hidden = {32, 32};
  args.checkpoint_replay_buffer = true;
  return args;
}

// progress.csv: the header and the rows as numbers (nan parsed as NaN).
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

inline std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

inline Csv ReadCsv(const std::string& path) {
  Csv csv;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  if (std::getline(in, line)) csv.columns = SplitCommas(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& cell : SplitCommas(line)) row.push_back(std::strtod(cell.c_str(), nullptr));
    EXPECT_EQ(row.size(), csv.columns.size()) << path << ": " << line;
    csv.rows.push_back(row);
  }
  return csv;
}

// The CSV text with the timing columns (which differ between runs by design) removed.
inline std::vector<std::string> CsvWithoutTiming(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> lines;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = SplitCommas(line);
    if (header) {
      for (const std::string& c : cells) keep.push_back(c != "steps_per_second" && c != "wall_seconds");
      header = false;
    }
    std::string kept;
    for (std::size_t i = 0; i < cells.size() && i < keep.size(); ++i) {
      if (keep[i]) kept += cells[i] + ",";
    }
    lines.push_back(kept);
  }
  return lines;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The actor parameters stored in a policy file.
inline torch::Tensor PolicyActor(const std::string& path) {
  const CheckpointReader reader(path, "sloshdock-policy-v1", "policy file");
  return reader.GetTensorAnyShape("actor");
}

// A tensor stored in a checkpoint.
inline torch::Tensor CheckpointTensor(const std::string& path, const std::string& name) {
  const CheckpointReader reader(path, "sloshdock-checkpoint-v1", "checkpoint");
  return reader.GetTensorAnyShape(name);
}


// Options of a test run: the folder, no progress lines, optionally resuming.
inline RunOptions QuietOptions(const std::string& folder, bool resume = false) {
  RunOptions options;
  options.out_dir = folder;
  options.resume = resume;
  options.progress = false;
  return options;
}

// Both runs produced the same log (apart from timing), the same exported actor and the same
// named checkpoint tensors, bit for bit.
inline void ExpectSameRun(const std::string& a, const std::string& b,
                          const std::vector<std::string>& checkpoint_tensors) {
  EXPECT_EQ(CsvWithoutTiming(a + "/progress.csv"), CsvWithoutTiming(b + "/progress.csv"));
  EXPECT_TRUE(torch::equal(PolicyActor(a + "/policy.pt"), PolicyActor(b + "/policy.pt")));
  for (const std::string& name : checkpoint_tensors) {
    EXPECT_TRUE(torch::equal(CheckpointTensor(a + "/checkpoint.pt", name),
                             CheckpointTensor(b + "/checkpoint.pt", name)))
        << name;
  }
}

// Pendulum-v1's worst possible episode: 200 steps of the largest cost pi^2 + 0.1 * 8^2 + 0.001 * 2^2.
constexpr double kWorstPendulumEpisodeReturn = -200.0 * (M_PI * M_PI + 6.4 + 0.004);

// The exported policy.pt of a finished Pendulum run loads, has the run's algorithm and
// dimensions, and reproduces the summary's final evaluation (EvaluatePolicy on the exported file
// with seed DeriveSeed(seed, 3)) with returns inside Pendulum's bounds.
inline void ExpectExportedPolicyMatchesSummary(const std::string& folder,
                                               const std::string& algorithm, std::uint64_t seed,
                                               const TrainSummary& summary) {
  const Policy policy = Policy::Load(folder + "/policy.pt");
  EXPECT_EQ(policy.algorithm(), algorithm);
  EXPECT_EQ(policy.task_name(), "pendulum");
  EXPECT_EQ(policy.observation_dim(), 3);
  EXPECT_EQ(policy.action_dim(), 1);
  const int episodes = static_cast<int>(summary.eval_returns.size());
  ASSERT_GT(episodes, 0);
  const EvaluationResult eval =
      EvaluatePolicy(policy, tasks::PendulumTask(), episodes, tasks::DeriveSeed(seed, 3));
  for (int k = 0; k < episodes; ++k) {
    EXPECT_TRUE(std::isfinite(eval.returns[k]));
    EXPECT_EQ(eval.returns[k], summary.eval_returns[k]);
    EXPECT_LE(eval.returns[k], 0.0);
    EXPECT_GE(eval.returns[k], kWorstPendulumEpisodeReturn);
  }
}

}  // namespace sloshdock::rl::train_test
