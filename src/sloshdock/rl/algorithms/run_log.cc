#include "sloshdock/rl/algorithms/run_log.h"

#include <fmt/format.h>

#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/rl/algorithms/policy.h"

namespace sloshdock::rl {

namespace {

// A CSV row without its last `timing` cells, and the same with those cells empty.
std::string WithoutTiming(const std::string& line, std::size_t timing) {
  std::size_t end = line.size();
  for (std::size_t k = 0; k < timing && end != std::string::npos; ++k) {
    end = end == 0 ? std::string::npos : line.rfind(',', end - 1);
  }
  return end == std::string::npos ? line : line.substr(0, end);
}
std::string TimingEmptied(const std::string& line, std::size_t timing) {
  return WithoutTiming(line, timing) + std::string(timing, ',');
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

ProgressLog::ProgressLog(std::string path, const std::vector<std::string>& columns,
                         std::size_t timing_columns)
    : path_(std::move(path)), columns_(columns.size()), timing_columns_(timing_columns) {
  SLOSHDOCK_ASSERT(timing_columns <= columns.size(), "timing columns are columns");
  for (std::size_t i = 0; i < columns.size(); ++i) text_ += (i ? "," : "") + columns[i];
  text_ += '\n';
  checkpoint_text_ = text_;
}

void ProgressLog::Append(const std::vector<std::optional<double>>& row) {
  SLOSHDOCK_ASSERT(row.size() == columns_, "progress row width");
  fmt::memory_buffer line;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i) line.push_back(',');
    if (row[i]) fmt::format_to(std::back_inserter(line), "{:.9g}", *row[i]);
  }
  const std::string text(line.data(), line.size());
  text_ += text + '\n';
  checkpoint_text_ += TimingEmptied(text, timing_columns_) + '\n';
  WriteFileAtomically(path_, text_);
}

void ProgressLog::Restore(const std::string& text) {
  // The rows of the file being continued (absent or unreadable: none).
  std::vector<std::string> on_disk;
  {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream file;
    if (in) file << in.rdbuf();
    on_disk = Lines(file.str());
  }
  const std::vector<std::string> restored = Lines(text);
  text_.clear();
  checkpoint_text_.clear();
  for (std::size_t i = 0; i < restored.size(); ++i) {
    const std::string values = WithoutTiming(restored[i], i == 0 ? 0 : timing_columns_);
    const bool same = i < on_disk.size() &&
                      WithoutTiming(on_disk[i], i == 0 ? 0 : timing_columns_) == values;
    text_ += (same ? on_disk[i] : i == 0 ? restored[i] : TimingEmptied(restored[i], timing_columns_)) + '\n';
    checkpoint_text_ += (i == 0 ? restored[i] : TimingEmptied(restored[i], timing_columns_)) + '\n';
  }
  WriteFileAtomically(path_, text_);
}

void EpisodeWindow::Add(const std::vector<tasks::EpisodeRecord>& finished) {
  for (const tasks::EpisodeRecord& e : finished) {
    ++total_;
    window_.push_back(e.episode_return);
    recent_.push_back(e.episode_return);
    if (recent_.size() > 10) recent_.pop_front();
  }
}

void EpisodeWindow::TakeWindow(double* mean, double* min, double* max) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  *mean = *min = *max = nan;
  if (!window_.empty()) {
    double sum = 0.0;
    *min = *max = window_.front();
    for (double r : window_) {
      sum += r;
      *min = std::min(*min, r);
      *max = std::max(*max, r);
    }
    *mean = sum / static_cast<double>(window_.size());
  }
  window_.clear();
}

double EpisodeWindow::RecentMean() const {
  if (recent_.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (double r : recent_) sum += r;
  return sum / static_cast<double>(recent_.size());
}

std::string EpisodeWindow::SaveState() const {
  std::ostringstream out;
  out.precision(17);
  out << total_ << ' ' << window_.size();
  for (double r : window_) out << ' ' << r;
  out << ' ' << recent_.size();
  for (double r : recent_) out << ' ' << r;
  return out.str();
}

void EpisodeWindow::LoadState(const std::string& state) {
  std::istringstream in(state);
  std::size_t n = 0;
  in >> total_ >> n;
  window_.assign(n, 0.0);
  for (double& r : window_) in >> r;
  in >> n;
  recent_.assign(n, 0.0);
  for (double& r : recent_) in >> r;
  if (in.fail()) throw InputError("checkpoint: the episode statistics are corrupt");
}

void ThrowDiverged(const std::string& algorithm, const std::string& quantity, double value,
                   std::int64_t step, const std::string& settings,
                   const std::string& checkpoint_path) {
  throw InputError(algorithm + " diverged at step " + std::to_string(step) + ": the " + quantity +
                   " is " + FormatNumber(value) + "; lower " + settings + ". The last checkpoint (" +
                   checkpoint_path + ", if written) holds the run before this");
}

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void WriteTrainSummary(const std::string& path, const std::string& algorithm,
                       const std::string& task, const TrainSummary& s) {
  auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  nlohmann::json j;
  j["algorithm"] = algorithm;
  j["task"] = task;
  j["steps"] = s.steps;
  j["wall_seconds"] = s.wall_seconds;
  j["cpu_seconds"] = s.cpu_seconds;
  j["episodes"] = s.episodes;
  j["recent_return_mean"] = number(s.recent_return_mean);
  j["eval_episodes"] = s.eval_returns.size();
  j["eval_return_mean"] = number(s.eval_return_mean);
  j["eval_return_std"] = number(s.eval_return_std);
  j["eval_returns"] = s.eval_returns;
  j["policy"] = s.policy_path;
  j["policy_step"] = s.policy_step;
  WriteFileAtomically(path, j.dump(2) + "\n");
}

TrainingRun::TrainingRun(const RunOptions& options, std::string algorithm, const tasks::Task& task,
                         const std::string& args_yaml)
    : out_dir_(options.out_dir),
      algorithm_(std::move(algorithm)),
      checkpoint_path_(options.out_dir + "/checkpoint.pt"),
      policy_path_(options.out_dir + "/policy.pt"),
      wall_start_(std::chrono::steady_clock::now()),
      cpu_start_(ProcessCpuSeconds()) {
  CreateDirectories(out_dir_);
  WriteFileAtomically(FilePath("resolved_config.yaml"),
                      "# sloshdock train --algo " + algorithm_ + " --task " + task.name() + "\n" +
                          args_yaml);
}

double TrainingRun::WallSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
}

TrainSummary TrainingRun::Finish(const tasks::Task& task, std::int64_t steps,
                                 const EpisodeWindow& episodes, int eval_episodes,
                                 std::uint64_t eval_seed, std::int64_t policy_step) const {
  TrainSummary summary;
  summary.steps = steps;
  summary.policy_step = policy_step;
  summary.episodes = episodes.total_episodes();
  summary.recent_return_mean = episodes.RecentMean();
  summary.policy_path = policy_path_;
  summary.eval_return_mean = std::numeric_limits<double>::quiet_NaN();
  summary.eval_return_std = std::numeric_limits<double>::quiet_NaN();
  if (eval_episodes > 0) {
    const EvaluationResult eval =
        EvaluatePolicy(Policy::Load(policy_path_), task, eval_episodes, eval_seed);
    summary.eval_returns = eval.returns;
    summary.eval_return_mean = eval.mean;
    summary.eval_return_std = eval.std;
  }
  summary.wall_seconds = WallSeconds();
  summary.cpu_seconds = ProcessCpuSeconds() - cpu_start_;
  WriteTrainSummary(FilePath("summary.json"), algorithm_, task.name(), summary);
  return summary;
}

}  // namespace sloshdock::rl
