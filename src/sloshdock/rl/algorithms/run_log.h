// What a training run reports while it runs: the per-iteration CSV (progress.csv), the window
// of recent episode returns, the progress line and the final summary.json. Shared by ppo.cc and
// sac.cc; torch-free.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl {

// A CSV file rewritten atomically after every row, so that a killed run keeps every row it
// logged; its text is also stored in checkpoints, so a resumed run continues the same file
// without the rows logged after the checkpoint. A cell without a value (std::nullopt, e.g. the
// validation columns on a row where no validation ran) is written empty; NaN is written "nan".
//
// The last `timing_columns` columns hold wall-clock measurements (steps per second, seconds).
// The checkpoint's copy has them empty, so that a checkpoint holds the same bytes in every run
// of one seed; a resumed run takes them back from the rows of the file it continues.
class ProgressLog {
 public:
  ProgressLog(std::string path, const std::vector<std::string>& columns,
              std::size_t timing_columns = 0);
  // Appends one row (same length as the columns) and rewrites the file.
  void Append(const std::vector<std::optional<double>>& row);
  // The file's text.
  const std::string& text() const { return text_; }
  // The text without the timing cells, for checkpoints.
  const std::string& checkpoint_text() const { return checkpoint_text_; }
  // Restores the text stored in a checkpoint and rewrites the file: each row the file on disk
  // already holds with the same values keeps its timing cells, the others have them empty.
  void Restore(const std::string& text);

 private:
  std::string path_;
  std::size_t columns_ = 0;
  std::size_t timing_columns_ = 0;
  std::string text_;
  std::string checkpoint_text_;
};

// Episode returns since the last log row, and the last ten overall.
class EpisodeWindow {
 public:
  void Add(const std::vector<tasks::EpisodeRecord>& finished);
  int total_episodes() const { return total_; }
  // Mean / min / max of the episodes since the last TakeWindow() (NaN when there were none),
  // then starts a new window.
  void TakeWindow(double* mean, double* min, double* max);
  // Mean of the last (up to) ten episodes, NaN when none finished yet.
  double RecentMean() const;
  std::string SaveState() const;
  void LoadState(const std::string& state);

 private:
  int total_ = 0;
  std::vector<double> window_;
  std::deque<double> recent_;
};

// Stops a run whose losses or gradients stopped being finite, before the optimiser step writes
// NaN into the networks: throws InputError naming the quantity, the step, the settings to
// lower and the checkpoint that still holds the run before it went wrong.
void ThrowDiverged(const std::string& algorithm, const std::string& quantity, double value,
                   std::int64_t step, const std::string& settings,
                   const std::string& checkpoint_path);

// Process CPU time [s] (all threads).
double ProcessCpuSeconds();

// Writes summary.json of a finished run atomically.
void WriteTrainSummary(const std::string& path, const std::string& algorithm,
                       const std::string& task, const TrainSummary& summary);

// The beginning and the end of a training run, the same for every algorithm: the run folder
// with its resolved config and file paths, the clocks, and the final deterministic evaluation
// of the exported policy with summary.json.
class TrainingRun {
 public:
  // Creates the folder and writes resolved_config.yaml (the Args as YAML).
  TrainingRun(const RunOptions& options, std::string algorithm, const tasks::Task& task,
              const std::string& args_yaml);
  const std::string& checkpoint_path() const { return checkpoint_path_; }
  const std::string& policy_path() const { return policy_path_; }
  std::string FilePath(const std::string& name) const { return out_dir_ + "/" + name; }
  double WallSeconds() const;

  // Evaluates policy.pt (already exported) for `eval_episodes` episodes from seed `eval_seed`
  // (none when 0), writes summary.json and returns the summary.
  TrainSummary Finish(const tasks::Task& task, std::int64_t steps, const EpisodeWindow& episodes,
                      int eval_episodes, std::uint64_t eval_seed,
                      std::int64_t policy_step) const;

 private:
  std::string out_dir_;
  std::string algorithm_;
  std::string checkpoint_path_;
  std::string policy_path_;
  std::chrono::steady_clock::time_point wall_start_;
  double cpu_start_ = 0.0;
};

}  // namespace sloshdock::rl
