// `sloshdock dock`: closed-loop docking episodes of a controller on the coupled slosh
// simulator, with the metrics of PHYSICS.md section 5, for one or several fill levels.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.h"
#include "csv_row.h"
#include "policy_task_config.h"
#include "table_statistics.h"
#include "data_paths.h"
#include "docking_setup.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/mpc/mpc_docking_controller.h"
#if defined(SLOSHDOCK_HAVE_RL)
#include <chrono>

#include "sloshdock/rl/policy.h"
#include "sloshdock/tasks/docking_task.h"
#endif

namespace sloshdock::cli {

namespace {

constexpr double kDegree = M_PI / 180.0;

struct DockOptions {
  std::string controller = "mpc";
  std::string config_path;  // "" = the built-in configs/mpc_docking.yaml
  std::string fills;  // comma-separated; empty = the config's tank.fill
  std::uint64_t seed = 1;
  int episodes = 1;
  int threads = 2;
  bool history = false;
  bool initial_state_from_config = false;
  std::string out_dir = "out/dock";
  std::string policy_path;       // --controller policy
  std::string task_config_path;  // --controller policy: the task's settings
};

struct EpisodeRecord {
  double fill = 0.0;
  dynamics::DockingEpisodeResult result;
  mpc::MpcPlannerStats planner;
};

// Writes the per-step history of one episode, with the MPC reference next to the state.
class HistoryWriter : public dynamics::DockingEpisodeObserver {
 public:
  // `controller` gives the reference columns (zero without one: a standalone policy).
  explicit HistoryWriter(const mpc::MpcDockingController* controller) : controller_(controller) {
    csv_ = "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,ref_x,ref_y,ref_z,ref_vx,ref_vy,ref_vz,"
           "qx,qy,qz,q4,wx_body,wy_body,wz_body,pendulum_deflection_deg,fs_x,fs_y,fs_z,taus_x,"
           "taus_y,taus_z,real_fx,real_fy,real_fz,real_mx,real_my,real_mz,impulse,"
           "position_error,speed,attitude_error_deg,rate_deg_s,port_s_gap,lateral_misalignment,"
           "closing_speed,lateral_speed,violation\n";
  }
  void OnStep(const dynamics::TankerState& s, const dynamics::TankerStepOutput& out,
              const dynamics::DockingErrors& e, const dynamics::DockingViolation& v) override {
    mpc::Vector6 ref = mpc::Vector6::Zero(), ref_dot;
    if (controller_ != nullptr) controller_->planner().Reference(s.time, &ref, &ref_dot);
    CsvRow row(&csv_);
    row.Add(s.time).AddAll(s.r_rsw).AddAll(s.v_rsw).AddAll(ref).AddAll(s.q_rsw_body.coeffs());
    row.AddAll(s.w_body);
    row.Add(std::acos(std::clamp(-s.pendulum_direction_body.x(), -1.0, 1.0)) / kDegree);
    row.AddAll(out.slosh_mean.force_body).AddAll(out.slosh_mean.torque_body);
    row.AddAll(out.pwm.realised).Add(out.pwm.impulse);
    row.Add(e.position).Add(e.speed).Add(e.attitude / kDegree).Add(e.rate / kDegree);
    row.Add(e.port_s_gap).Add(e.lateral_misalignment).Add(e.closing_speed).Add(e.lateral_speed);
    row.Add(v.Max());
  }
  const std::string& csv() const { return csv_; }

 private:
  const mpc::MpcDockingController* controller_;
  std::string csv_;
};

std::vector<double> ParseFills(const std::string& text, double config_fill) {
  std::vector<double> fills;
  if (text.empty()) return {config_fill};
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    double fill = 0.0;
    try {
      fill = std::stod(item);
    } catch (const std::exception&) {
      throw InputError("option '--fill' = '" + item + "' is not a number: allowed numbers in (0, 1)");
    }
    RequireInOpenRange("--fill", fill, 0.0, 1.0);
    fills.push_back(fill);
  }
  return fills;
}

#if defined(SLOSHDOCK_HAVE_RL)
// The task a policy flies: its kind from the policy's task name (a policy of another task is
// refused), its settings from --task-config or the training run's task_config.yaml.
tasks::DockingTaskSpec PolicyTaskSpec(const DockOptions& options) {
  const rl::Policy policy = rl::Policy::Load(options.policy_path);
  const std::string task = policy.task_name();
  const tasks::DockingTaskKind* kind = nullptr;
  static constexpr tasks::DockingTaskKind kKinds[] = {tasks::DockingTaskKind::kStandalone,
                                                      tasks::DockingTaskKind::kMpcGuided,
                                                      tasks::DockingTaskKind::kResidual};
  for (const tasks::DockingTaskKind& k : kKinds) {
    if (task == tasks::TaskName(k)) kind = &k;
  }
  if (kind == nullptr) {
    throw InputError("policy '" + options.policy_path + "' was trained on task '" + task +
                     "'; `sloshdock dock` flies policies of docking, docking_mpc or "
                     "docking_residual");
  }
  tasks::DockingTaskSpec spec = tasks::DefaultDockingTaskSpec(*kind);
  const std::string config = PolicyTaskConfigPath(options.task_config_path, options.policy_path);
  if (!config.empty()) {
    const ConfigNode root = ConfigNode::LoadFile(config);
    tasks::ReadDockingTaskSpec(root, &spec);
    root.RequireAllKeysUsed();
  }
  spec.mode = tasks::TaskMode::kTest;
  tasks::DockingTask probe(spec);
  if (probe.observation_space().dim() != policy.observation_dim() ||
      probe.action_space().dim() != policy.action_dim()) {
    throw InputError("policy '" + options.policy_path + "' expects " +
                     std::to_string(policy.observation_dim()) + " observations, task '" + task +
                     "' with these settings gives " + std::to_string(probe.observation_space().dim()) +
                     " (pass the training run's task config with --task-config)");
  }
  return spec;
}

// One deterministic policy episode of the task at `fill` from `seed`, with its metrics.
void FlyPolicy(const std::string& policy_path, tasks::DockingTaskSpec spec, double fill,
               std::uint64_t seed, std::string* history, EpisodeRecord* record) {
  const auto wall_start = std::chrono::steady_clock::now();
  const rl::Policy policy = rl::Policy::Load(policy_path);
  spec.fill = fill;
  tasks::DockingTask task(spec);
  Eigen::VectorXd observation(task.observation_space().dim());
  Eigen::VectorXd action(task.action_space().dim());
  Eigen::VectorXd info(task.info_names().size());
  task.Reset(seed, observation);
  HistoryWriter writer(task.controller());
  tasks::StepOutcome outcome;
  do {
    policy.Act(observation, action);
    outcome = task.Step(action, observation, info);
    if (history != nullptr) {
      writer.OnStep(task.state(), task.last_step_output(), task.monitor().last_errors(),
                    task.monitor().last_violation());
    }
  } while (!outcome.terminated && !outcome.truncated);
  record->result.seed = seed;
  record->result.metrics = task.metrics();
  record->result.success = task.metrics().outcome == dynamics::DockingOutcome::kDocked;
  if (task.controller() != nullptr) record->planner = task.controller()->planner().stats();
  if (history != nullptr) *history = writer.csv();
  record->result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}
#endif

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
  // The MPC-only controller's settings (a policy flies its own task's settings instead).
  DockingSetup base;
  if (!policy_mode) base = LoadDockingSetup(options.config_path, std::nullopt);
  if (options.initial_state_from_config && !base.has_initial_state) {
    throw InputError("option '--initial-state-from-config' needs an initial_state section in " +
                     (options.config_path.empty() ? std::string(kBuiltInMpcDockingName)
                                                  : options.config_path));
  }
#if defined(SLOSHDOCK_HAVE_RL)
  // A policy flies its own task (in test mode, at each fill), from the task settings it was
  // trained with: --task-config, else task_config.yaml beside the policy, else the defaults.
  std::optional<tasks::DockingTaskSpec> policy_task;
  if (policy_mode) policy_task = PolicyTaskSpec(options);
#endif
#if defined(SLOSHDOCK_HAVE_RL)
  const double default_fill = policy_task ? (policy_task->fill != 0.0 ? policy_task->fill
                                                                       : policy_task->tanker.slosh.fill)
                                          : base.tanker.slosh.fill;
#else
  const double default_fill = base.tanker.slosh.fill;
#endif
  const std::vector<double> fills = ParseFills(options.fills, default_fill);
  // The MPC-only episodes' vehicles, one per fill (a policy's task builds its own).
  std::vector<dynamics::TankerModel> models;
  for (double fill : policy_mode ? std::vector<double>() : fills) {
    dynamics::TankerSpec spec = base.tanker;
    spec.slosh.fill = fill;
    models.push_back(dynamics::BuildTankerModel(spec));
  }
  CreateDirectories(options.out_dir);

  // Episodes (fill-major), spread over worker threads; results are stored by index, so the
  // output does not depend on the thread count.
  const int total = static_cast<int>(fills.size()) * options.episodes;
  const bool write_history = options.history || total == 1;
  std::vector<EpisodeRecord> records(total);
  std::vector<std::string> histories(write_history ? total : 0);
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex print_mutex;
  auto ReportProgress = [&](const EpisodeRecord& record, double fill, std::uint64_t seed) {
    const int finished = ++done;
    std::lock_guard<std::mutex> lock(print_mutex);
    if (total <= 20 || finished % std::max(1, total / 10) == 0 || finished == total) {
      std::fprintf(stderr, "dock: %d/%d episodes (fill %.0f %%, seed %llu: %s in %.0f s)\n",
                   finished, total, 100.0 * fill, static_cast<unsigned long long>(seed),
                   ToString(record.result.metrics.outcome), record.result.metrics.elapsed_time);
    }
  };
  auto worker = [&]() {
    for (int index = next++; index < total; index = next++) {
      const int f = index / options.episodes;
      const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(index % options.episodes);
      EpisodeRecord& record = records[index];
      record.fill = fills[f];
#if defined(SLOSHDOCK_HAVE_RL)
      if (policy_mode) {
        FlyPolicy(options.policy_path, *policy_task, fills[f], seed,
                  write_history ? &histories[index] : nullptr, &record);
        ReportProgress(record, fills[f], seed);
        continue;
      }
#endif
      const dynamics::TankerModel& model = models[f];
      Rng rng(seed);
      const dynamics::TankerState initial =
          options.initial_state_from_config
              ? base.initial_state
              : dynamics::SampleDockingInitialState(base.scenario, model.orbit.mean_motion, &rng);
      mpc::MpcDockingController controller(base.mpc, base.attitude, base.scenario, model);
      HistoryWriter history(&controller);
      record.result = dynamics::RunDockingEpisode(model, base.scenario, &controller, initial, seed,
                                                  write_history ? &history : nullptr);
      record.planner = controller.planner().stats();
      if (write_history) histories[index] = history.csv();
      ReportProgress(record, fills[f], seed);
    }
  };
  // Ipopt's sequential MUMPS is not thread-safe: its episodes run one at a time.
  int threads = std::min(options.threads, total);
  if (base.mpc.backend == mpc::QpBackend::kIpopt && threads > 1) {
    std::fprintf(stderr, "dock: mpc.solver ipopt is not thread-safe; running on one thread\n");
    threads = 1;
  }
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (std::thread& thread : pool) thread.join();

  // Per-episode table (failed episodes included, with their reason).
  std::string csv =
      "fill,seed,outcome,success,contact,violated,time_to_dock_s,lateral_misalignment_m,"
      "closing_speed_m_s,lateral_speed_m_s,attitude_error_deg,rate_deg_s,final_port_distance_m,"
      "control_effort_N_s,slosh_force_rms_N,slosh_torque_rms_N_m,peak_zone_violation_m,"
      "peak_keep_out_violation_m,peak_speed_violation_m_s,plans,qp_failures,mean_qp_iterations,"
      "mean_qp_ms,max_slack,wall_time_s\n";
  for (const EpisodeRecord& r : records) {
    const dynamics::DockingEpisodeMetrics& m = r.result.metrics;
    const dynamics::DockingErrors& e = m.final_errors;
    const double solves = std::max(1, r.planner.qp_solves);
    CsvRow row(&csv);
    row.Add(r.fill).Add(static_cast<unsigned long long>(r.result.seed)).Add(ToString(m.outcome));
    row.Add(r.result.success).Add(m.contact).Add(m.violated).Add(m.elapsed_time);
    row.Add(e.lateral_misalignment).Add(e.closing_speed).Add(e.lateral_speed);
    row.Add(e.attitude / kDegree).Add(e.rate / kDegree).Add(e.position);
    row.Add(m.control_effort).Add(m.slosh_force_rms).Add(m.slosh_torque_rms);
    row.Add(m.peak_violation.zone).Add(m.peak_violation.keep_out).Add(m.peak_violation.speed);
    row.Add(r.planner.plans).Add(r.planner.failures).Add(r.planner.total_iterations / solves);
    row.Add(1e3 * r.planner.total_solve_time_s / solves).Add(r.planner.max_slack);
    row.Add(r.result.wall_time_s);
  }

  // Aggregates per fill: the success ratio with its 95 % Wilson interval, failures by reason,
  // and mean +- sample std of each metric over the successful episodes (PHYSICS.md 5).
  nlohmann::json summary;
  summary["controller"] = options.controller;
  summary["config"] = options.config_path.empty() ? kBuiltInMpcDockingName : options.config_path;
  if (!options.policy_path.empty()) summary["policy"] = options.policy_path;
  summary["episodes_per_fill"] = options.episodes;
  summary["first_seed"] = options.seed;
  std::string table =
      "| fill | success (95 % CI) | lateral misalignment (m) | closing speed (m/s) | "
      "attitude error (deg) | control effort (N s) | time to dock (s) | "
      "slosh force RMS last 100 s (N) | peak violation | failures |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  const std::vector<dynamics::DockingOutcome> failure_kinds = {
      dynamics::DockingOutcome::kContactOutOfTolerance, dynamics::DockingOutcome::kSpeedViolation,
      dynamics::DockingOutcome::kLeftZone, dynamics::DockingOutcome::kKeepOut,
      dynamics::DockingOutcome::kTimeLimit, dynamics::DockingOutcome::kNonFinite};
  for (std::size_t f = 0; f < fills.size(); ++f) {
    std::vector<double> lateral, closing, attitude, effort, time, slosh, torque, wall;
    int successes = 0;
    double peak = 0.0;
    nlohmann::json failures = nlohmann::json::object();
    std::string failure_text;
    for (dynamics::DockingOutcome kind : failure_kinds) failures[ToString(kind)] = 0;
    for (int i = 0; i < options.episodes; ++i) {
      const EpisodeRecord& r = records[f * options.episodes + i];
      const dynamics::DockingEpisodeMetrics& m = r.result.metrics;
      peak = std::max(peak, m.peak_violation.Max());
      wall.push_back(r.result.wall_time_s);
      if (!r.result.success) {
        failures[ToString(m.outcome)] = failures[ToString(m.outcome)].get<int>() + 1;
        continue;
      }
      ++successes;
      lateral.push_back(m.final_errors.lateral_misalignment);
      closing.push_back(m.final_errors.closing_speed);
      attitude.push_back(m.final_errors.attitude / kDegree);
      effort.push_back(m.control_effort);
      time.push_back(m.elapsed_time);
      slosh.push_back(m.slosh_force_rms);
      torque.push_back(m.slosh_torque_rms);
    }
    for (dynamics::DockingOutcome kind : failure_kinds) {
      const int count = failures[ToString(kind)].get<int>();
      if (count > 0) failure_text += fmt::format("{}{} {}", failure_text.empty() ? "" : ", ", ToString(kind), count);
    }
    if (failure_text.empty()) failure_text = "none";
    const double ratio = static_cast<double>(successes) / options.episodes;
    const auto [low, high] = WilsonInterval(successes, options.episodes);
    const MeanStd p = ComputeMeanStd(lateral), c = ComputeMeanStd(closing),
                  a = ComputeMeanStd(attitude), u = ComputeMeanStd(effort),
                  t = ComputeMeanStd(time), s = ComputeMeanStd(slosh), q = ComputeMeanStd(torque),
                  w = ComputeMeanStd(wall);
    nlohmann::json entry = {{"fill", fills[f]},
                            {"success_ratio", ratio},
                            {"success_ratio_95ci", {low, high}},
                            {"failures", failures},
                            {"peak_violation", peak},
                            {"lateral_misalignment_m", {p.mean, p.stddev}},
                            {"closing_speed_m_s", {c.mean, c.stddev}},
                            {"attitude_error_deg", {a.mean, a.stddev}},
                            {"control_effort_N_s", {u.mean, u.stddev}},
                            {"time_to_dock_s", {t.mean, t.stddev}},
                            {"slosh_force_rms_N", {s.mean, s.stddev}},
                            {"slosh_torque_rms_N_m", {q.mean, q.stddev}},
                            {"wall_time_per_episode_s", {w.mean, w.stddev}}};
    summary["fills"].push_back(entry);
    table += fmt::format("| {:.0f} % | {:.1f} % ({:.1f}-{:.1f}) | {} | {} | {} | {} | {} | {} | {:.3g} | {} |\n",
                         100.0 * fills[f], 100.0 * ratio, 100.0 * low, 100.0 * high,
                         FormatMeanStd(p, 4), FormatMeanStd(c, 4), FormatMeanStd(a, 3),
                         FormatMeanStd(u, 1), FormatMeanStd(t, 0), FormatMeanStd(s, 3), peak,
                         failure_text);
  }
  table += "\nMeans +- sample std over the successful episodes; success = contact within every "
           "tolerance with no constraint violated (PHYSICS.md 5).\n";
  WriteFileAtomically(options.out_dir + "/episodes.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(options.out_dir + "/table.md", table);
#if defined(SLOSHDOCK_HAVE_RL)
  if (policy_mode) {
    WriteFileAtomically(options.out_dir + "/resolved_config.yaml",
                        tasks::DockingTaskSpecToYaml(*policy_task));
  } else {
    WriteFileAtomically(options.out_dir + "/resolved_config.yaml", DockingSetupToYaml(base));
  }
#else
  WriteFileAtomically(options.out_dir + "/resolved_config.yaml", DockingSetupToYaml(base));
#endif
  if (write_history) {
    for (int index = 0; index < total; ++index) {
      const std::string name = total == 1 ? "history.csv"
                                          : fmt::format("history_fill{:.0f}_seed{}.csv",
                                                        100.0 * records[index].fill,
                                                        records[index].result.seed);
      WriteFileAtomically(options.out_dir + "/" + name, histories[index]);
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
  command->add_option("--controller", options->controller,
                      "controller: mpc (the MPC-only baseline) or policy (a trained policy, --policy)")
      ->capture_default_str();
  command->add_option("--policy", options->policy_path,
                      "--controller policy: a policy.pt trained on docking, docking_mpc or "
                      "docking_residual");
  command->add_option("--task-config", options->task_config_path,
                      "--controller policy: the task settings (default: task_config.yaml beside "
                      "the policy, else the built-in ones); run in test mode at each --fill");
  command->add_option("--config", options->config_path,
                      "--controller mpc: YAML config (vehicle, scenario, mpc, attitude; default: "
                      "the built-in copy of configs/mpc_docking.yaml)");
  command->add_option("--fill", options->fills,
                      "fill fraction(s) in (0, 1), comma-separated (default: the config's tank.fill)");
  command->add_option("--seed", options->seed,
                      "seed of the first episode; episode i uses seed + i (random initial state of "
                      "PHYSICS.md 5)")
      ->capture_default_str();
  command->add_option("--episodes", options->episodes, "episodes per fill level")->capture_default_str();
  command->add_option("--threads", options->threads, "worker threads")->capture_default_str();
  command->add_flag("--history", options->history, "write each episode's history CSV");
  command->add_flag("--initial-state-from-config", options->initial_state_from_config,
                    "start every episode from the config's initial_state instead of a random one");
  command->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  command->callback([options]() { RunDock(*options); });
}

}  // namespace sloshdock::cli
