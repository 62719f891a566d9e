// `sloshdock stabilize`: test-mode episodes of the planar Zero-G lab platform (docs/physics.md 6: a
// random start, 100 s, four random pushes, all lab effects), flown by the planar MPC on its own
// or by a trained policy, with the stabilisation metrics of the paper's lab test: the fraction
// of episodes that are stable again after every push, the time to re-stabilise per push, the
// mean position and rotation errors and the thruster impulse.
//
// The command needs the tasks library, which the CLI links through sloshdock::rl; like train and
// eval-policy it exists only in builds with the RL layer (SLOSHDOCK_HAVE_RL).
#if defined(SLOSHDOCK_HAVE_RL)

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sloshdock/eval/planar_job.h"
#include "sloshdock/eval/planar_runs.h"
#include "sloshdock/eval/process_group.h"
#include "sloshdock/eval/table_statistics.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::cli {

namespace {

struct StabilizeOptions {
  std::string controller = "mpc";
  std::string policy_path;
  std::string task_config;  // empty: the task's defaults (= configs/tasks/<task>.yaml)
  int episodes = 20;
  std::uint64_t seed = 1;
  int threads = 2;
  std::string out_dir = "out/stabilize";
  bool resume = false;
};

void RunStabilize(const StabilizeOptions& options) {
  if (options.controller != "mpc" && options.controller != "policy") {
    throw InputError("option '--controller' = '" + options.controller +
                     "' is not allowed: allowed mpc, policy");
  }
  RequireInRange("--episodes", options.episodes, 1, 1000000);
  RequireInRange("--threads", options.threads, 1, 64);

  if (options.controller == "policy" && options.policy_path.empty()) {
    throw InputError("option '--policy' is required with '--controller policy'");
  }
  if (options.controller == "mpc" && !options.policy_path.empty()) {
    throw InputError("option '--policy' needs '--controller policy'");
  }
  // The task: planar_lab_mpc for the MPC, the policy's own task otherwise, with the settings
  // the policy was trained with (--task-config, else task_config.yaml beside it, else the
  // defaults).
  const PlanarMethod method = options.controller == "policy"
                                  ? PlanarMethod::Policy(options.policy_path, options.task_config)
                                  : PlanarMethod::Mpc(options.task_config);
  CreateDirectories(options.out_dir);

  // Episodes, a job of the Monte Carlo engine (threads, mpirun ranks, --resume); episode i uses
  // seed S + i and is stored at index i, so the output depends on neither count.
  const int total = options.episodes;
  PlanarJobOptions job;
  job.episodes = total;
  job.seed = options.seed;
  job.threads = options.threads;
  job.out_dir = options.out_dir;
  job.resume = options.resume;
  const PlanarJobResult flown = FlyPlanarJob(method, job);
  if (!ProcessGroup::Get().is_writer()) return;
  const std::vector<PlanarEpisodeRecord>& records = flown.records;
  const double wall = flown.run.wall_seconds;

  // Per-episode table.
  const int pushes = method.pushes();
  std::string csv = PlanarEpisodeCsvHeader(pushes);
  std::vector<const PlanarEpisodeRecord*> all;
  for (const PlanarEpisodeRecord& r : records) {
    AppendPlanarEpisodeCsvRow(r, pushes, &csv);
    all.push_back(&r);
  }

  // Aggregates: means +- sample standard deviations over episodes; re-stabilisation times over
  // the pushes that were recovered from.
  const PlanarAggregate a = AggregatePlanar(all, pushes);
  const std::string task_name = method.task_name(), algorithm = method.algorithm();
  nlohmann::json summary;
  summary["controller"] = options.controller;
  summary["algorithm"] = algorithm;
  summary["policy"] = options.policy_path;
  summary["task"] = task_name;
  summary["task_config"] = method.task_config();
  summary["first_seed"] = options.seed;
  summary.update(a.ToJson());
  summary["steps_per_s"] = a.steps / std::max(wall, 1e-9);
  const MeanStd& pos = a.position_error;
  const MeanStd& rot = a.rotation_error;
  const MeanStd& imp = a.impulse;
  const int successes = a.successes;
  const double fraction = a.success_ratio();
  std::string header = "| controller | episodes | stable after every push |";
  std::string rule = "|---|---|---|";
  std::string row = fmt::format("| {} | {} | {:.1f} % ({}/{}) |",
                                options.controller == "mpc" ? "mpc" : algorithm + " (" + task_name + ")",
                                total, 100.0 * fraction, successes, total);
  for (int p = 0; p < pushes; ++p) {
    const MeanStd& s = a.restabilise[p];
    header += fmt::format(" re-stabilise push {} (s) |", p + 1);
    rule += "---|";
    row += s.count > 0 ? fmt::format(" {:.1f} +- {:.1f} ({}/{}) |", s.mean, s.stddev, s.count, total)
                       : fmt::format(" never (0/{}) |", total);
  }
  header += " position error (m) | rotation error (deg) | impulse (N s) |\n";
  rule += "---|---|---|\n";
  row += fmt::format(" {} | {} | {} |\n", FormatMeanStd(pos, 4), FormatMeanStd(rot, 3), FormatMeanStd(imp, 1));
  const std::string table = header + rule + row;

  WriteFileAtomically(options.out_dir + "/episodes.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(options.out_dir + "/table.md", table);
  WriteFileAtomically(options.out_dir + "/resolved_config.yaml", method.ResolvedConfigYaml());
  std::printf("%s", table.c_str());
  std::printf("%d episodes, %.0f control steps/s on %d thread(s); wrote "
              "%s/{episodes.csv,summary.json,table.md,resolved_config.yaml}\n",
              total, a.steps / std::max(wall, 1e-9), flown.run.threads,
              options.out_dir.c_str());
}

}  // namespace

void RegisterStabilizeCommand(CLI::App* app) {
  auto options = std::make_shared<StabilizeOptions>();
  CLI::App* command = app->add_subcommand(
      "stabilize", "Test-mode episodes of the planar lab platform (random start, 100 s, four "
                   "random pushes): fraction stable after every push, time to re-stabilise, "
                   "errors, impulse; writes episodes.csv, summary.json, table.md");
  command->add_option("--controller", options->controller, "mpc (the planar MPC alone) | policy")
      ->capture_default_str();
  command->add_option("--policy", options->policy_path,
                      "exported policy (policy.pt) of task planar_lab or planar_lab_mpc");
  command->add_option("--task-config", options->task_config,
                      "task YAML (configs/tasks/planar_lab[_mpc].yaml; default: task_config.yaml beside "
                      "the policy, else the defaults); "
                      "task.mode is always test");
  command->add_option("--episodes", options->episodes, "episodes")->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the first episode; episode i uses seed + i")
      ->capture_default_str();
  command->add_option("--threads", options->threads, "worker threads")->capture_default_str();
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->add_flag("--resume", options->resume,
                    "continue an interrupted run of the same job in --out: fly only the episodes "
                    "missing from its eval_state.txt");
  command->callback([options]() { RunStabilize(*options); });
}

}  // namespace sloshdock::cli

#endif  // SLOSHDOCK_HAVE_RL
