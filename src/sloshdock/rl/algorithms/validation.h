// Periodic validation during training: every `validation_every` environment steps the current
// deterministic policy plays `validation_episodes` episodes on fresh copies of the task, episode k
// reset with seed DeriveSeed(validation_seed, k) (the same episodes every time, so that the curve
// compares like with like), and the success ratio, mean return and mean length go into
// progress.csv. Shared by ppo.cc and sac.cc, which pass their deterministic actor as a callback;
// torch-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sloshdock/tasks/task.h"

namespace sloshdock::rl {

// The deterministic action (inside the task's action bounds) for one raw observation. It must
// leave the training state alone: no normaliser update, no draw from a training generator.
using ActFunction = std::function<void(const Eigen::Ref<const Eigen::VectorXd>& observation,
                                       Eigen::Ref<Eigen::VectorXd> action)>;

// The outcome of a batch of deterministic episodes, one entry per episode in episode order.
struct EpisodeBatch {
  std::vector<double> returns;  // undiscounted sums of rewards
  std::vector<int> lengths;     // [steps]
  // 1 when the episode's last step had info "success" == 1, else 0; empty when the task lists
  // no "success" info.
  std::vector<int> successes;
};

// Plays `episodes` (>= 1) episodes of `act` on one Clone() of `prototype` (which is not
// touched), episode k reset with seed DeriveSeed(seed, k) and run to its end (terminated or
// truncated).
EpisodeBatch RunDeterministicEpisodes(const ActFunction& act, const tasks::Task& prototype,
                                      int episodes, std::uint64_t seed);

// One validation: where it ran and its three statistics.
struct ValidationResult {
  std::int64_t step = 0;        // environment steps of the run when it ran
  int episodes = 0;
  double success_ratio = 0.0;   // fraction of successful episodes; NaN without "success" info
  double return_mean = 0.0;
  double length_mean = 0.0;     // [steps]
};

// The best validation of a run so far (SacArgs::keep_best_validation): a result improves on it
// when its success ratio is higher, or equal with a higher mean return (a NaN success ratio,
// a task without "success" info, compares by return alone); the earliest wins a tie. Saved in
// checkpoints as text, so that a resumed run keeps the same policy.
class BestValidation {
 public:
  bool empty() const { return step_ < 0; }
  std::int64_t step() const { return step_; }  // -1 while empty
  // Takes `result` and returns true when it improves on the best so far (or is the first).
  bool Offer(const ValidationResult& result);
  std::string SaveState() const;
  // Throws InputError on text that SaveState did not write.
  void LoadState(const std::string& state);

 private:
  std::int64_t step_ = -1;
  double success_ratio_ = 0.0;
  double return_mean_ = 0.0;
};

// RunDeterministicEpisodes summarised.
ValidationResult Validate(const ActFunction& act, const tasks::Task& prototype, int episodes,
                          std::uint64_t seed, std::int64_t step);

// Whether a validation is due after the steps (previous_steps, steps]: a positive multiple of
// `every` lies in that interval. Never when every == 0 (validation off). A function of the step
// counts only, so a resumed run continues the schedule.
bool ValidationDue(std::int64_t previous_steps, std::int64_t steps, std::int64_t every);

// The progress.csv columns of a validation, in order: validation_step,
// validation_success_ratio, validation_return_mean, validation_length_mean.
const std::vector<std::string>& ValidationColumns();

// The cells of those columns: the result's values, or all empty on a row without a
// validation; the success ratio is empty too for a task without "success" info.
std::vector<std::optional<double>> ValidationCells(const std::optional<ValidationResult>& result);

// The progress line of a validation on stderr, e.g.
// "ppo  validation at step 4096: success 0.8  return -123.4  length 200 (10 episodes)".
void PrintValidation(const std::string& algorithm, const ValidationResult& result);

}  // namespace sloshdock::rl
