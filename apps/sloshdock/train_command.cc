// `sloshdock train`: trains PPO or SAC on a task. The Args come from the struct defaults, then
// --config, then the command-line overrides; the run folder gets what rl/algorithms/train.h lists.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>

#include "commands.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/rl/io/args_fields.h"
#include "sloshdock/rl/algorithms/train.h"
#include "sloshdock/tasks/task_registry.h"

namespace sloshdock::cli {

namespace {

struct TrainOptions {
  std::string task;
  std::string algo;
  std::string config_path;
  std::string task_config_path;  // empty: the task's defaults
  std::int64_t steps = 0;  // each override applies only when given (the *_given flags)
  std::int64_t seed = 0;
  int threads = 0;
  bool steps_given = false;
  bool seed_given = false;
  bool threads_given = false;
  std::string out_dir;  // empty: out/train/<task>_<algo>_seed<S>
  bool resume = false;
  bool quiet = false;
  bool print_config = false;
};

// Applies one command-line override and re-validates, so that an error names the option too.
template <class Args, class Apply>
void Override(const char* option, bool given, Args* args, Apply apply) {
  if (!given) return;
  apply(args);
  try {
    rl::ValidateArgs(*args);
  } catch (const InputError& e) {
    throw InputError(std::string("option '") + option + "': " + e.what());
  }
}

// Defaults, then the config file, then --steps, --seed and --threads.
template <class Args>
Args ResolveArgs(const TrainOptions& options) {
  Args args = options.config_path.empty() ? Args{} : rl::LoadArgsFile<Args>(options.config_path);
  rl::ValidateArgs(args);
  Override("--steps", options.steps_given, &args,
           [&](Args* a) { a->total_steps = options.steps; });
  Override("--seed", options.seed_given, &args, [&](Args* a) {
    // A negative seed stays negative through the visitor's signed copy, so the range check sees it.
    a->seed = static_cast<std::uint64_t>(options.seed);
  });
  Override("--threads", options.threads_given, &args,
           [&](Args* a) { a->num_threads = options.threads; });
  return args;
}

void PrintSummary(const rl::TrainSummary& summary) {
  fmt::print("train: {} steps in {:.1f} s wall, {:.1f} s CPU; {} training episodes", summary.steps,
             summary.wall_seconds, summary.cpu_seconds, summary.episodes);
  if (summary.episodes > 0) fmt::print(" (recent mean return {:.4g})", summary.recent_return_mean);
  fmt::print("\n");
  if (summary.eval_returns.empty() || !std::isfinite(summary.eval_return_mean)) {
    fmt::print("  final evaluation: not run (final_eval_episodes 0)\n");
  } else {
    fmt::print("  final evaluation: mean return {:.4f} +- {:.4f} over {} episodes\n",
               summary.eval_return_mean, summary.eval_return_std, summary.eval_returns.size());
  }
  fmt::print("  policy: {}\n", summary.policy_path);
}

template <class Args, class Train>
void RunAlgorithm(const TrainOptions& options, Train train) {
  const Args args = ResolveArgs<Args>(options);
  // The task name and its config are checked before anything is printed or written.
  const std::unique_ptr<tasks::Task> task =
      tasks::MakeTaskFromFile(options.task, options.task_config_path);
  if (options.print_config) {
    fmt::print("# sloshdock train --task {} --algo {}: resolved config\n{}", options.task,
               options.algo, rl::ArgsToYaml(args));
    return;
  }
  rl::RunOptions run;
  run.out_dir = options.out_dir.empty()
                    ? fmt::format("out/train/{}_{}_seed{}", options.task, options.algo, args.seed)
                    : options.out_dir;
  run.resume = options.resume;
  run.progress = !options.quiet;
  if (!options.quiet) {
    fmt::print(stderr, "train: {} on {}, {} steps, seed {}, into {}{}\n", options.algo,
               options.task, args.total_steps, args.seed, run.out_dir,
               run.resume ? " (resuming)" : "");
  }
  // The task's resolved settings beside the run's (a policy is flown on the same task later).
  const std::string task_yaml = task->ConfigYaml();
  if (!task_yaml.empty()) {
    CreateDirectories(run.out_dir);
    WriteFileAtomically(run.out_dir + "/task_config.yaml", task_yaml);
  }
  PrintSummary(train(args, *task, run));
  fmt::print("  wrote {}/{{progress.csv,resolved_config.yaml,checkpoint.pt,policy.pt,summary.json}}\n",
             run.out_dir);
}

void RunTrain(const TrainOptions& options) {
  if (options.algo == "ppo") {
    RunAlgorithm<rl::PpoArgs>(options, rl::TrainPpo);
  } else if (options.algo == "sac") {
    RunAlgorithm<rl::SacArgs>(options, rl::TrainSac);
  } else {
    throw InputError("option '--algo' = '" + options.algo + "' is not allowed: allowed ppo, sac");
  }
}

std::string TaskList() {
  std::string list;
  for (const std::string& name : tasks::TaskNames()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

}  // namespace

void RegisterTrainCommand(CLI::App* app) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* command = app->add_subcommand(
      "train", "Train PPO or SAC on a task; writes progress.csv, resolved_config.yaml, "
               "checkpoint.pt, policy.pt and summary.json into the run folder");
  command->add_option("--task", options->task, "task to train on: " + TaskList())->required();
  command->add_option("--algo", options->algo, "algorithm: ppo or sac")->required();
  command->add_option("--config", options->config_path,
                      "YAML file of Args fields (see configs/rl/ and the field list below); "
                      "absent fields keep their defaults");
  command->add_option("--task-config", options->task_config_path,
                      "task YAML file (configs/tasks/; default: the task's built-in settings); "
                      "its resolved copy is written to the run folder as task_config.yaml");
  command->add_option("--steps", options->steps, "override total_steps");
  command->add_option("--seed", options->seed, "override seed");
  command->add_option("--threads", options->threads, "override num_threads");
  command->add_option("--out", options->out_dir,
                      "run folder (default out/train/<task>_<algo>_seed<S>)");
  command->add_flag("--resume", options->resume,
                    "continue from the run folder's checkpoint.pt (bit-identical to an "
                    "uninterrupted run)");
  command->add_flag("--quiet", options->quiet, "no progress lines on stderr");
  command->add_flag("--print-config", options->print_config,
                    "print the resolved config as YAML and exit without training");
  command->footer("\nPPO config fields (YAML keys):\n" + rl::ArgsHelp(rl::PpoArgs{}) +
                  "\nSAC config fields (YAML keys):\n" + rl::ArgsHelp(rl::SacArgs{}));
  command->callback([options, command]() {
    options->steps_given = command->count("--steps") > 0;
    options->seed_given = command->count("--seed") > 0;
    options->threads_given = command->count("--threads") > 0;
    RunTrain(*options);
  });
}

}  // namespace sloshdock::cli
