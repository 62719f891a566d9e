#include "sloshdock/rl/algorithms/validation.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

#include "sloshdock/common/error.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::rl {

EpisodeBatch RunDeterministicEpisodes(const ActFunction& act, const tasks::Task& prototype,
                                      int episodes, std::uint64_t seed) {
  if (episodes < 1) ThrowOutOfRange("episodes", episodes, "[1, inf)");
  std::unique_ptr<tasks::Task> task = prototype.Clone();
  const std::vector<std::string>& info_names = task->info_names();
  int success_index = -1;
  for (std::size_t i = 0; i < info_names.size(); ++i) {
    if (info_names[i] == "success") success_index = static_cast<int>(i);
  }
  Eigen::VectorXd observation(prototype.observation_space().dim());
  Eigen::VectorXd action(prototype.action_space().dim());
  Eigen::VectorXd info(static_cast<Eigen::Index>(info_names.size()));
  EpisodeBatch batch;
  for (int k = 0; k < episodes; ++k) {
    task->Reset(tasks::DeriveSeed(seed, static_cast<std::uint64_t>(k)), observation);
    double episode_return = 0.0;
    int length = 0;
    for (;;) {
      act(observation, action);
      const tasks::StepOutcome outcome = task->Step(action, observation, info);
      episode_return += outcome.reward;
      ++length;
      if (outcome.terminated || outcome.truncated) break;
    }
    batch.returns.push_back(episode_return);
    batch.lengths.push_back(length);
    if (success_index >= 0) batch.successes.push_back(info[success_index] == 1.0 ? 1 : 0);
  }
  return batch;
}

bool BestValidation::Offer(const ValidationResult& result) {
  bool better = empty();
  if (!better) {
    const bool ratios = std::isfinite(result.success_ratio) && std::isfinite(success_ratio_);
    if (ratios && result.success_ratio != success_ratio_) {
      better = result.success_ratio > success_ratio_;
    } else {
      better = result.return_mean > return_mean_;
    }
  }
  if (better) {
    step_ = result.step;
    success_ratio_ = result.success_ratio;
    return_mean_ = result.return_mean;
  }
  return better;
}

std::string BestValidation::SaveState() const {
  // Hexadecimal floats: the numbers come back bit for bit.
  char text[128];
  std::snprintf(text, sizeof text, "%lld %a %a", static_cast<long long>(step_), success_ratio_,
                return_mean_);
  return text;
}

void BestValidation::LoadState(const std::string& state) {
  long long step = 0;
  char ratio[64], mean[64];
  if (std::sscanf(state.c_str(), "%lld %63s %63s", &step, ratio, mean) != 3 || step < -1) {
    throw InputError("best validation state '" + state + "' is not 'step ratio mean'");
  }
  step_ = step;
  success_ratio_ = std::strtod(ratio, nullptr);
  return_mean_ = std::strtod(mean, nullptr);
}

ValidationResult Validate(const ActFunction& act, const tasks::Task& prototype, int episodes,
                          std::uint64_t seed, std::int64_t step) {
  const EpisodeBatch batch = RunDeterministicEpisodes(act, prototype, episodes, seed);
  ValidationResult result;
  result.step = step;
  result.episodes = episodes;
  double return_sum = 0.0, length_sum = 0.0;
  for (int k = 0; k < episodes; ++k) {
    return_sum += batch.returns[k];
    length_sum += batch.lengths[k];
  }
  result.return_mean = return_sum / episodes;
  result.length_mean = length_sum / episodes;
  if (batch.successes.empty()) {
    result.success_ratio = std::numeric_limits<double>::quiet_NaN();
  } else {
    int successes = 0;
    for (int s : batch.successes) successes += s;
    result.success_ratio = static_cast<double>(successes) / episodes;
  }
  return result;
}

bool ValidationDue(std::int64_t previous_steps, std::int64_t steps, std::int64_t every) {
  return every > 0 && steps / every > previous_steps / every;
}

const std::vector<std::string>& ValidationColumns() {
  static const std::vector<std::string> columns = {
      "validation_step", "validation_success_ratio", "validation_return_mean",
      "validation_length_mean"};
  return columns;
}

std::vector<std::optional<double>> ValidationCells(const std::optional<ValidationResult>& result) {
  if (!result) return std::vector<std::optional<double>>(ValidationColumns().size());
  std::optional<double> ratio;
  if (std::isfinite(result->success_ratio)) ratio = result->success_ratio;
  return {static_cast<double>(result->step), ratio, result->return_mean, result->length_mean};
}

void PrintValidation(const std::string& algorithm, const ValidationResult& result) {
  const std::string success =
      std::isfinite(result.success_ratio) ? FormatNumber(result.success_ratio) : "n/a";
  std::fprintf(stderr,
               "%s  validation at step %lld: success %s  return %.1f  length %.0f "
               "(%d episodes)\n",
               algorithm.c_str(), static_cast<long long>(result.step), success.c_str(),
               result.return_mean, result.length_mean, result.episodes);
}

}  // namespace sloshdock::rl
