// `sloshdock stabilize`: test-mode episodes of the planar Zero-G lab platform (PHYSICS.md 6: a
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
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.h"
#include "csv_row.h"
#include "policy_task_config.h"
#include "table_statistics.h"
#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/dynamics/planar/planar_platform_yaml.h"
#include "sloshdock/rl/policy.h"
#include "sloshdock/tasks/planar_lab_task.h"

namespace sloshdock::cli {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct StabilizeOptions {
  std::string controller = "mpc";
  std::string policy_path;
  std::string task_config;  // empty: the task's defaults (= configs/tasks/<task>.yaml)
  int episodes = 20;
  std::uint64_t seed = 1;
  int threads = 2;
  std::string out_dir = "out/stabilize";
};

// One test episode, reduced to its metrics.
struct StabilizeRecord {
  std::uint64_t seed = 0;
  bool success = false;      // stable again after every push (the task's "success")
  bool terminated = false;   // left the floor / non-finite
  std::vector<double> push_time;        // [s]
  std::vector<double> restabilise_time; // time from the push to the first stable instant [s], NaN: never
  double first_stable_time = kNaN;      // first stable instant after the start [s]
  double mean_position_error = 0.0;     // over all control instants [m]
  double mean_rotation_error = 0.0;     // [deg]
  double impulse = 0.0;                 // total thruster impulse [N s]
  double episode_return = 0.0;
  int steps = 0;
  double wall_time_s = 0.0;
};

// JSON has no NaN: missing values become null.
nlohmann::json Number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

// Flies one test episode of `prototype`'s copy with the MPC's wrench or the policy's action.
StabilizeRecord RunEpisode(const tasks::PlanarLabTask& prototype, const rl::Policy* policy,
                           std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  tasks::PlanarLabTask task = prototype;
  Eigen::VectorXd observation(task.observation_space().dim());
  Eigen::VectorXd info(task.info_names().size());
  Eigen::VectorXd action(3);
  const int i_stable = task.InfoIndex("stable"), i_push = task.InfoIndex("push");
  const int i_time = task.InfoIndex("time"), i_success = task.InfoIndex("success");
  const int i_position = task.InfoIndex("position_error");
  const int i_rotation = task.InfoIndex("rotation_error_deg");
  const int i_impulse = task.InfoIndex("impulse");

  StabilizeRecord r;
  r.seed = seed;
  task.Reset(seed, observation);
  int open_push = -1;  // index of the last push not yet re-stabilised from
  for (;;) {
    if (policy == nullptr) {
      task.MpcAction(action);
    } else {
      policy->Act(observation, action);
    }
    const tasks::StepOutcome outcome = task.Step(action, observation, info);
    ++r.steps;
    r.episode_return += outcome.reward;
    r.impulse += info[i_impulse];
    r.mean_position_error += info[i_position];
    r.mean_rotation_error += info[i_rotation];
    const double t = info[i_time];
    if (info[i_push] == 1.0) {
      r.push_time.push_back(t);
      r.restabilise_time.push_back(kNaN);
      open_push = static_cast<int>(r.push_time.size()) - 1;
    }
    if (info[i_stable] == 1.0) {
      if (!std::isfinite(r.first_stable_time)) r.first_stable_time = t;
      if (open_push >= 0) {
        r.restabilise_time[open_push] = t - r.push_time[open_push];
        open_push = -1;
      }
    }
    if (outcome.terminated || outcome.truncated) {
      r.terminated = outcome.terminated;
      r.success = info[i_success] == 1.0;
      break;
    }
  }
  // Pushes that never came (a terminated episode) count as not re-stabilised.
  const std::size_t pushes = task.push_steps().size();
  while (r.push_time.size() < pushes) {
    r.push_time.push_back(kNaN);
    r.restabilise_time.push_back(kNaN);
  }
  r.mean_position_error /= r.steps;
  r.mean_rotation_error /= r.steps;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void RunStabilize(const StabilizeOptions& options) {
  if (options.controller != "mpc" && options.controller != "policy") {
    throw InputError("option '--controller' = '" + options.controller +
                     "' is not allowed: allowed mpc, policy");
  }
  RequireInRange("--episodes", options.episodes, 1, 1000000);
  RequireInRange("--threads", options.threads, 1, 64);

  // The task: planar_lab_mpc for the MPC, the policy's own task otherwise.
  std::string task_name = "planar_lab_mpc";
  std::string algorithm = "mpc";
  if (options.controller == "policy") {
    if (options.policy_path.empty()) {
      throw InputError("option '--policy' is required with '--controller policy'");
    }
    const rl::Policy policy = rl::Policy::Load(options.policy_path);
    task_name = policy.task_name();
    algorithm = policy.algorithm();
    if (task_name != "planar_lab" && task_name != "planar_lab_mpc") {
      throw InputError("policy '" + options.policy_path + "' was trained on task '" + task_name +
                       "'; stabilize flies policies of planar_lab or planar_lab_mpc");
    }
  } else if (!options.policy_path.empty()) {
    throw InputError("option '--policy' needs '--controller policy'");
  }
  const bool with_mpc = task_name == "planar_lab_mpc";
  tasks::PlanarLabTaskSpec spec = tasks::DefaultPlanarLabTaskSpec(with_mpc);
  // The settings the policy was trained with: --task-config, else task_config.yaml beside the
  // policy, else the defaults.
  const std::string task_config = options.controller == "policy"
                                      ? PolicyTaskConfigPath(options.task_config, options.policy_path)
                                      : options.task_config;
  if (!task_config.empty()) {
    const ConfigNode root = ConfigNode::LoadFile(task_config);
    tasks::ReadPlanarLabTaskSpec(root, with_mpc, &spec);
    root.RequireAllKeysUsed();
  }
  spec.mode = tasks::PlanarLabMode::kTest;  // always the test protocol
  const tasks::PlanarLabTask prototype(spec, with_mpc);
  if (options.controller == "policy") {
    const rl::Policy policy = rl::Policy::Load(options.policy_path);
    if (policy.observation_dim() != prototype.observation_space().dim() ||
        policy.action_dim() != prototype.action_space().dim()) {
      throw InputError(fmt::format(
          "policy '{}' has observation/action sizes {}/{}, task '{}' has {}/{}",
          options.policy_path, policy.observation_dim(), policy.action_dim(), task_name,
          prototype.observation_space().dim(), prototype.action_space().dim()));
    }
  }
  CreateDirectories(options.out_dir);

  // Episodes on worker threads; episode i uses seed S + i and is stored at index i, so the
  // output does not depend on the thread count. Each worker loads its own policy copy.
  const int total = options.episodes;
  std::vector<StabilizeRecord> records(total);
  std::atomic<int> next{0}, done{0};
  std::mutex print_mutex;
  auto worker = [&]() {
    std::optional<rl::Policy> policy;
    if (options.controller == "policy") policy.emplace(rl::Policy::Load(options.policy_path));
    for (int index = next++; index < total; index = next++) {
      const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(index);
      records[index] = RunEpisode(prototype, policy ? &*policy : nullptr, seed);
      const int finished = ++done;
      std::lock_guard<std::mutex> lock(print_mutex);
      if (total <= 20 || finished % std::max(1, total / 10) == 0 || finished == total) {
        std::fprintf(stderr, "stabilize: %d/%d episodes (seed %llu: %s, %.1f s wall)\n", finished,
                     total, static_cast<unsigned long long>(seed),
                     records[index].success ? "stable after every push" : "not stabilised",
                     records[index].wall_time_s);
      }
    }
  };
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int i = 0; i < std::min(options.threads, total); ++i) pool.emplace_back(worker);
  for (std::thread& thread : pool) thread.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // Per-episode table.
  const int pushes = spec.pushes.count;
  std::string csv = "seed,stable_after_every_push,terminated";
  for (int p = 1; p <= pushes; ++p) csv += fmt::format(",push{}_time_s,push{}_restabilise_s", p, p);
  csv += ",first_stable_s,mean_position_error_m,mean_rotation_error_deg,impulse_N_s,return,steps,"
         "wall_time_s\n";
  for (const StabilizeRecord& r : records) {
    CsvRow row(&csv);
    row.Add(static_cast<unsigned long long>(r.seed)).Add(r.success).Add(r.terminated);
    for (int p = 0; p < pushes; ++p) row.AddOptional(r.push_time[p]).AddOptional(r.restabilise_time[p]);
    row.AddOptional(r.first_stable_time).Add(r.mean_position_error).Add(r.mean_rotation_error);
    row.Add(r.impulse).Add(r.episode_return).Add(r.steps).Add(r.wall_time_s);
  }

  // Aggregates: means +- sample standard deviations over episodes; re-stabilisation times over
  // the pushes that were recovered from.
  int successes = 0;
  long steps = 0;
  std::vector<double> position, rotation, impulse, wall_times;
  std::vector<std::vector<double>> restabilise(pushes);
  std::vector<int> recovered(pushes, 0);
  for (const StabilizeRecord& r : records) {
    successes += r.success ? 1 : 0;
    steps += r.steps;
    position.push_back(r.mean_position_error);
    rotation.push_back(r.mean_rotation_error);
    impulse.push_back(r.impulse);
    wall_times.push_back(r.wall_time_s);
    for (int p = 0; p < pushes; ++p) {
      if (std::isfinite(r.restabilise_time[p])) {
        restabilise[p].push_back(r.restabilise_time[p]);
        ++recovered[p];
      }
    }
  }
  const double fraction = static_cast<double>(successes) / total;
  const MeanStd pos = ComputeMeanStd(position), rot = ComputeMeanStd(rotation), imp = ComputeMeanStd(impulse),
              wt = ComputeMeanStd(wall_times);
  nlohmann::json summary;
  summary["controller"] = options.controller;
  summary["algorithm"] = algorithm;
  summary["policy"] = options.policy_path;
  summary["task"] = task_name;
  summary["task_config"] = task_config;
  summary["episodes"] = total;
  summary["first_seed"] = options.seed;
  summary["stable_after_every_push"] = {{"episodes", successes}, {"fraction", fraction}};
  for (int p = 0; p < pushes; ++p) {
    const MeanStd s = ComputeMeanStd(restabilise[p]);
    summary["restabilise_time_s"].push_back({{"push", p + 1},
                                             {"recovered", recovered[p]},
                                             {"mean", Number(s.mean)},
                                             {"std", Number(s.stddev)}});
  }
  summary["mean_position_error_m"] = {Number(pos.mean), Number(pos.stddev)};
  summary["mean_rotation_error_deg"] = {Number(rot.mean), Number(rot.stddev)};
  summary["impulse_N_s"] = {Number(imp.mean), Number(imp.stddev)};
  summary["wall_time_per_episode_s"] = {Number(wt.mean), Number(wt.stddev)};
  summary["steps_per_s"] = steps / std::max(wall, 1e-9);

  std::string header = "| controller | episodes | stable after every push |";
  std::string rule = "|---|---|---|";
  std::string row = fmt::format("| {} | {} | {:.1f} % ({}/{}) |",
                                options.controller == "mpc" ? "mpc" : algorithm + " (" + task_name + ")",
                                total, 100.0 * fraction, successes, total);
  for (int p = 0; p < pushes; ++p) {
    const MeanStd s = ComputeMeanStd(restabilise[p]);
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
  WriteFileAtomically(options.out_dir + "/resolved_config.yaml", tasks::PlanarLabTaskSpecToYaml(spec, with_mpc));
  std::printf("%s", table.c_str());
  std::printf("%d episodes, %.0f control steps/s on %d thread(s); wrote "
              "%s/{episodes.csv,summary.json,table.md,resolved_config.yaml}\n",
              total, steps / std::max(wall, 1e-9), std::min(options.threads, total),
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
  command->callback([options]() { RunStabilize(*options); });
}

}  // namespace sloshdock::cli

#endif  // SLOSHDOCK_HAVE_RL
