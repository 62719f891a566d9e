// `sloshdock eval-policy`: deterministic evaluation episodes of an exported policy (policy.pt)
// on its task, with the returns per episode and their mean +- std.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/tasks/task_registry.h"
#include "sloshdock/tasks/vector_env.h"

namespace sloshdock::cli {

namespace {

struct EvalPolicyOptions {
  std::string task;
  std::string policy_path;
  int episodes = 100;
  std::uint64_t seed = 12345;
  std::string out_dir;  // empty: print only
};

void RunEvalPolicy(const EvalPolicyOptions& options) {
  RequireInRange("--episodes", options.episodes, 1, 1e7);
  const rl::Policy policy = rl::Policy::Load(options.policy_path);
  // A policy only makes sense on the task it was trained on.
  if (policy.task_name() != options.task) {
    throw InputError("policy '" + options.policy_path + "' was trained on task '" +
                     policy.task_name() + "', not on '--task " + options.task + "'");
  }
  const std::unique_ptr<tasks::Task> task = tasks::MakeTask(options.task);
  const rl::EvaluationResult result =
      rl::EvaluatePolicy(policy, *task, options.episodes, options.seed);

  fmt::print("eval-policy: {} policy on {}: mean return {:.4f} +- {:.4f} over {} episodes "
             "(min {:.4f}, max {:.4f})\n",
             policy.algorithm(), options.task, result.mean, result.std, result.returns.size(),
             result.min, result.max);
  if (options.out_dir.empty()) return;

  // Episode k was reset with DeriveSeed(seed, k): its seed is recorded so it can be replayed.
  CreateDirectories(options.out_dir);
  std::string csv = "episode,seed,return,length\n";
  double mean_length = 0.0;
  for (std::size_t k = 0; k < result.returns.size(); ++k) {
    const int length = k < result.lengths.size() ? result.lengths[k] : 0;
    csv += fmt::format("{},{},{:.10g},{}\n", k, tasks::DeriveSeed(options.seed, k),
                       result.returns[k], length);
    mean_length += length;
  }
  if (!result.returns.empty()) mean_length /= static_cast<double>(result.returns.size());
  nlohmann::json summary;
  summary["task"] = options.task;
  summary["policy"] = options.policy_path;
  summary["algorithm"] = policy.algorithm();
  summary["episodes"] = result.returns.size();
  summary["seed"] = options.seed;
  summary["return_mean"] = result.mean;
  summary["return_std"] = result.std;
  summary["return_min"] = result.min;
  summary["return_max"] = result.max;
  summary["mean_length"] = mean_length;
  WriteFileAtomically(options.out_dir + "/returns.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  fmt::print("  wrote {}/{{returns.csv,summary.json}}\n", options.out_dir);
}

}  // namespace

void RegisterEvalPolicyCommand(CLI::App* app) {
  auto options = std::make_shared<EvalPolicyOptions>();
  CLI::App* command = app->add_subcommand(
      "eval-policy", "Deterministic episodes of a trained policy (policy.pt from `sloshdock "
                     "train`): mean +- std of the returns; with --out, returns.csv and summary.json");
  command->add_option("--task", options->task, "task the policy was trained on")->required();
  command->add_option("--policy", options->policy_path, "exported policy file (policy.pt)")
      ->required();
  command->add_option("--episodes", options->episodes, "evaluation episodes")->capture_default_str();
  command->add_option("--seed", options->seed,
                      "evaluation seed; episode k is reset with a seed derived from it and k")
      ->capture_default_str();
  command->add_option("--out", options->out_dir, "output folder (default: print only)");
  command->callback([options]() { RunEvalPolicy(*options); });
}

}  // namespace sloshdock::cli
