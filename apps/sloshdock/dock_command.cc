// `sloshdock dock`: closed-loop docking episodes of a controller on the coupled slosh
// simulator, with the metrics of docs/physics.md section 5, for one or several fill levels.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sloshdock/eval/data_paths.h"
#include "sloshdock/eval/docking_job.h"
#include "sloshdock/eval/docking_aggregate.h"
#include "sloshdock/eval/docking_episode_csv.h"
#include "sloshdock/eval/docking_method.h"
#include "sloshdock/eval/docking_setup.h"
#include "sloshdock/eval/process_group.h"
#include "sloshdock/eval/shipped_models.h"
#include "sloshdock/eval/table_statistics.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::cli {

namespace {

struct DockOptions {
  std::string controller = "mpc";
  std::string config_path;  // "" = the built-in configs/mpc_docking.yaml
  std::string fills;  // comma-separated; empty = the config's tank.fill
  std::uint64_t seed = 1;
  int episodes = 1;
  int threads = 2;
  bool history = false;
  bool initial_state_from_config = false;
  bool resume = false;
  std::string out_dir = "out/dock";
  std::string policy_path;       // --controller policy
  std::string task_config_path;  // --controller policy: the task's settings
  std::string method;            // "" or an eval method name: mpc or a shipped docking model
  std::string models_dir;        // --method: "" = ShippedDataDirectory()/models
  std::string slosh_table;       // "" = the vehicle's own equivalent-pendulum table
  std::string faults_path;       // "" = no faults (tanker_faults.h)
  std::string fdir;              // "on" / "off": the fault detection; "" = the config's
};

// --method NAME, as in an evaluation's episodes.csv: mpc is the MPC-only controller, any other
// name the shipped model models/docking/NAME/policy.pt (or under --models).
void ApplyMethod(bool controller_given, DockOptions* options) {
  if (options->method.empty()) return;
  if (controller_given || !options->policy_path.empty()) {
    throw InputError("option '--method' replaces --controller and --policy: give one or the other");
  }
  const std::string policy = DockingMethodPolicyPath("option '--method'", options->method, options->models_dir);
  options->controller = policy.empty() ? "mpc" : "policy";
  options->policy_path = policy;
}

void RunDock(const DockOptions& options) {
  const bool policy_mode = options.controller == "policy";
#if defined(SLOSHDOCK_HAVE_RL)
  const char* allowed = "allowed mpc, policy";
#else
  const char* allowed = "allowed mpc (policy needs a build with SLOSHDOCK_WITH_TORCH=ON)";
  if (policy_mode) {
    throw InputError("option '--controller' = 'policy' is not available in this build: " +
                     std::string(allowed));
  }
#endif
  if (options.controller != "mpc" && !policy_mode) {
    throw InputError("option '--controller' = '" + options.controller + "' is not allowed: " +
                     allowed);
  }
  if (policy_mode && options.policy_path.empty()) {
    throw InputError("option '--controller' = 'policy' needs --policy FILE (a policy.pt of "
                     "`sloshdock train` on docking, docking_mpc or docking_residual)");
  }
  if (!policy_mode && !options.policy_path.empty()) {
    throw InputError("option '--policy' is only used with --controller policy");
  }
  RequireInRange("--episodes", options.episodes, 1, 1000000);
  RequireInRange("--threads", options.threads, 1, 64);
  // The MPC-only controller's settings, or the policy on its own task (in test mode, at each
  // fill) with the settings it was trained with: --task-config, else task_config.yaml beside the
  // policy, else the defaults.
  DockingMethod method =
      policy_mode
          ? DockingMethod::Policy(options.policy_path, options.task_config_path)
          : DockingMethod::Mpc(LoadDockingSetup(options.config_path, std::nullopt),
                               options.config_path.empty() ? kBuiltInMpcDockingName
                                                           : options.config_path,
                               options.initial_state_from_config);
  // The option's table file is read here, once for the whole job.
  const SloshTableOption table_option = options.slosh_table.empty()
                                     ? SloshTableOption()
                                     : ResolveSloshTableOption("--slosh-table", options.slosh_table);
  const std::string& table_path = table_option.path;
  if (!table_path.empty()) method.SetSloshTable(table_option);
  if (!options.faults_path.empty()) method.SetFaults(LoadFaultsOption("--faults", options.faults_path));
  ApplyFdirOption("--fdir", options.fdir, &method);
  const std::vector<double> fills = ParseFillList("--fill", options.fills, method.default_fill());
  CreateDirectories(options.out_dir);

  // Episodes (fill-major), a job of the Monte Carlo engine: over worker threads and, under
  // mpirun, the ranks; results by index, so the output depends on neither count. Its state
  // file in --out lets --resume fly only what an interrupted run left.
  const int total = static_cast<int>(fills.size()) * options.episodes;
  const bool write_history = options.history || total == 1;
  DockingJobOptions job;
  job.fills = fills;
  job.episodes_per_fill = options.episodes;
  job.seed = options.seed;
  job.threads = options.threads;
  job.out_dir = options.out_dir;
  job.resume = options.resume;
  job.histories = write_history;
  const DockingJobResult flown = FlyDockingJob(method, job);
  if (!ProcessGroup::Get().is_writer()) return;
  const std::vector<DockingEpisodeRecord>& records = flown.records;

  // Per-episode table (failed episodes included, with their reason).
  std::string csv = DockingEpisodeCsvHeader();
  for (const DockingEpisodeRecord& r : records) AppendDockingEpisodeCsvRow(r, &csv);

  // Aggregates per fill: the success ratio with its 95 % Wilson interval, failures by reason,
  // and mean +- sample std of each metric over the successful episodes (docs/physics.md 5).
  nlohmann::json summary;
  summary["controller"] = options.controller;
  summary["config"] = options.config_path.empty() ? kBuiltInMpcDockingName : options.config_path;
  if (!options.policy_path.empty()) summary["policy"] = options.policy_path;
  if (!table_path.empty()) summary["slosh_table"] = table_path;
  if (!options.faults_path.empty()) summary["faults"] = options.faults_path;
  if (!options.fdir.empty()) summary["fdir"] = options.fdir;
  summary["episodes_per_fill"] = options.episodes;
  summary["first_seed"] = options.seed;
  std::string table =
      "| fill | success (95 % CI) | docked precisely (95 % CI) | lateral misalignment (m) | "
      "closing speed (m/s) | attitude error (deg) | control effort (N s) | fuel floor (N s) | "
      "effort / floor | time to dock (s) | slosh force RMS last 100 s (N) | peak violation | "
      "docked / safe abort / unsafe (%) | passive-safe share | faults detected / isolated | "
      "failures |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t f = 0; f < fills.size(); ++f) {
    std::vector<const DockingEpisodeRecord*> group;
    for (int i = 0; i < options.episodes; ++i) group.push_back(&records[f * options.episodes + i]);
    const DockingAggregate a = AggregateDocking(group);
    nlohmann::json entry = a.ToJson();
    entry["fill"] = fills[f];
    summary["fills"].push_back(entry);
    table += fmt::format(
        "| {:.0f} % | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3g} | {} | {} | {} | {} |\n",
        100.0 * fills[f], FormatRatio(a.success_ratio(), a.success_low, a.success_high),
        FormatRatio(a.precise_ratio(), a.precise_low, a.precise_high),
        FormatMeanStd(a.lateral_misalignment, 4), FormatMeanStd(a.closing_speed, 4),
        FormatMeanStd(a.attitude_error_deg, 3), FormatMeanStd(a.control_effort, 1),
        FormatMeanStd(a.fuel_floor, 1), FormatMeanStd(a.effort_over_floor, 2),
        FormatMeanStd(a.time_to_dock, 0), FormatMeanStd(a.slosh_force_rms, 3), a.peak_violation,
        a.OutcomeClassText(), FormatMeanStd(a.passive_safe_share, 3), a.FaultText(), a.FailureText());
  }
  table += std::string("\n") + kDockingTableFootnote;
  WriteFileAtomically(options.out_dir + "/episodes.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(options.out_dir + "/table.md", table);
  // The settings as flown: with one fill, tank.fill is that fill (`cfd replay` reads the liquid
  // from it); with several, resolved_config.yaml keeps the config's and each fill with histories
  // gets its own resolved_config_fillNN.yaml.
  WriteFileAtomically(options.out_dir + "/resolved_config.yaml",
                      method.ResolvedConfigYaml(fills.size() == 1 ? fills[0] : -1.0));
  if (write_history && fills.size() > 1) {
    for (double fill : fills) {
      WriteFileAtomically(fmt::format("{}/resolved_config_fill{:.0f}.yaml", options.out_dir, 100.0 * fill),
                          method.ResolvedConfigYaml(fill));
    }
  }
  std::printf("%s", table.c_str());
  std::printf("wrote %s/{episodes.csv,summary.json,table.md,resolved_config.yaml%s}\n",
              options.out_dir.c_str(), write_history ? ",history*.csv" : "");
}

}  // namespace

void RegisterDockCommand(CLI::App* app) {
  auto options = std::make_shared<DockOptions>();
  CLI::App* command = app->add_subcommand(
      "dock", "Closed-loop docking episodes on the coupled slosh simulator; writes episodes.csv, "
              "summary.json (means +- std per fill), table.md and, for single episodes, history.csv");
  CLI::Option* controller = command->add_option(
      "--controller", options->controller,
      "controller: mpc (the MPC-only baseline) or policy (a trained policy, --policy)");
  controller->capture_default_str();
  command->add_option("--method", options->method,
                      "instead of --controller/--policy: an eval method name, mpc or a shipped "
                      "docking model (ppo, sac, ppo_mpc, sac_mpc, residual_sac_mpc), to re-fly an "
                      "episodes.csv row");
  command->add_option("--models", options->models_dir,
                      "--method: folder holding docking/<method>/policy.pt (default: the shipped "
                      "models/, found relative to the program)");
  command->add_option("--policy", options->policy_path,
                      "--controller policy: a policy.pt trained on docking, docking_mpc or "
                      "docking_residual");
  command->add_option("--task-config", options->task_config_path,
                      "--controller policy: the task settings (default: task_config.yaml beside "
                      "the policy, else the built-in ones); run in test mode at each --fill");
  command->add_option("--config", options->config_path,
                      "--controller mpc: YAML config (vehicle, scenario, mpc, attitude; default: "
                      "the built-in copy of configs/mpc_docking.yaml)");
  command->add_option("--slosh-table", options->slosh_table,
                      "equivalent-pendulum table CSV (fill_height,volume_fraction,freq_param,"
                      "slosh_mass_fraction,pendulum_length_over_R[,damping_ratio]) for the vehicle "
                      "instead of the config's (default: the built-in one)");
  command->add_option("--faults", options->faults_path,
                      "a YAML file whose faults section (navigation errors, thruster faults, mass "
                      "and slosh truth; docs/robustness.md) the truth flies; the controller keeps "
                      "its nominal model");
  command->add_option("--fdir", options->fdir,
                      "on or off: the vehicle's thruster fault detection and isolation (default: "
                      "the config's, on; docs/robustness.md)");
  command->add_option("--fill", options->fills,
                      "fill fraction(s) in (0, 1), comma-separated (default: the config's tank.fill)");
  command->add_option("--seed", options->seed,
                      "seed of the first episode; episode i uses seed + i (random initial state of "
                      "docs/physics.md 5)")
      ->capture_default_str();
  command->add_option("--episodes", options->episodes, "episodes per fill level")->capture_default_str();
  command->add_option("--threads", options->threads, "worker threads")->capture_default_str();
  command->add_flag("--history", options->history, "write each episode's history CSV");
  command->add_flag("--initial-state-from-config", options->initial_state_from_config,
                    "start every episode from the config's initial_state instead of a random one");
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->add_flag("--resume", options->resume,
                    "continue an interrupted run of the same job in --out: fly only the episodes "
                    "missing from its eval_state.txt");
  command->callback([options, controller]() {
    DockOptions resolved = *options;
    ApplyMethod(controller->count() > 0, &resolved);
    RunDock(resolved);
  });
}

}  // namespace sloshdock::cli
