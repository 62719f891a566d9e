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
#include "docking_setup.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/mpc/mpc_docking_controller.h"

namespace sloshdock::cli {

namespace {

constexpr double kDegree = M_PI / 180.0;

struct DockOptions {
  std::string controller = "mpc";
  std::string config_path = "configs/mpc_docking.yaml";
  std::string fills;  // comma-separated; empty = the config's tank.fill
  std::uint64_t seed = 1;
  int episodes = 1;
  int threads = 2;
  bool history = false;
  bool initial_state_from_config = false;
  std::string out_dir = "out/dock";
};

struct EpisodeRecord {
  double fill = 0.0;
  dynamics::DockingEpisodeResult result;
  mpc::MpcPlannerStats planner;
};

// Writes the per-step history of one episode, with the MPC reference next to the state.
class HistoryWriter : public dynamics::DockingEpisodeObserver {
 public:
  explicit HistoryWriter(const mpc::MpcDockingController* controller) : controller_(controller) {
    csv_ = "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,ref_x,ref_y,ref_z,ref_vx,ref_vy,ref_vz,"
           "qx,qy,qz,q4,wx_body,wy_body,wz_body,pendulum_deflection_deg,fs_x,fs_y,fs_z,taus_x,"
           "taus_y,taus_z,real_fx,real_fy,real_fz,real_mx,real_my,real_mz,impulse,"
           "position_error,speed,attitude_error_deg,rate_deg_s,violation\n";
  }
  void OnStep(const dynamics::TankerState& s, const dynamics::TankerStepOutput& out,
              const dynamics::DockingErrors& e, const dynamics::DockingViolation& v) override {
    mpc::Vector6 ref, ref_dot;
    controller_->planner().Reference(s.time, &ref, &ref_dot);
    fmt::memory_buffer row;
    auto put = [&](double x) { fmt::format_to(std::back_inserter(row), "{:.10g},", x); };
    put(s.time);
    for (int i = 0; i < 3; ++i) put(s.r_rsw(i));
    for (int i = 0; i < 3; ++i) put(s.v_rsw(i));
    for (int i = 0; i < 6; ++i) put(ref(i));
    for (int i = 0; i < 4; ++i) put(s.q_rsw_body.coeffs()(i));
    for (int i = 0; i < 3; ++i) put(s.w_body(i));
    put(std::acos(std::clamp(-s.pendulum_direction_body.x(), -1.0, 1.0)) / kDegree);
    for (int i = 0; i < 3; ++i) put(out.slosh_mean.force_body(i));
    for (int i = 0; i < 3; ++i) put(out.slosh_mean.torque_body(i));
    for (int i = 0; i < 6; ++i) put(out.pwm.realised(i));
    put(out.pwm.impulse);
    put(e.position);
    put(e.speed);
    put(e.attitude / kDegree);
    put(e.rate / kDegree);
    fmt::format_to(std::back_inserter(row), "{:.10g}\n", v.Max());
    csv_.append(row.data(), row.size());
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

struct Aggregate {
  double mean = 0.0, stddev = 0.0;
};
Aggregate MeanStd(const std::vector<double>& values) {
  Aggregate a;
  if (values.empty()) return a;
  for (double v : values) a.mean += v;
  a.mean /= values.size();
  for (double v : values) a.stddev += (v - a.mean) * (v - a.mean);
  a.stddev = values.size() > 1 ? std::sqrt(a.stddev / (values.size() - 1)) : 0.0;
  return a;
}

void RunDock(const DockOptions& options) {
  if (options.controller != "mpc") {
    throw InputError("option '--controller' = '" + options.controller +
                     "' is not available yet: allowed mpc");
  }
  RequireInRange("--episodes", options.episodes, 1, 1000000);
  RequireInRange("--threads", options.threads, 1, 64);
  const DockingSetup base = LoadDockingSetup(options.config_path, std::nullopt);
  if (options.initial_state_from_config && !base.has_initial_state) {
    throw InputError("option '--initial-state-from-config' needs an initial_state section in " +
                     options.config_path);
  }
  const std::vector<double> fills = ParseFills(options.fills, base.tanker.slosh.fill);
  std::vector<dynamics::TankerModel> models;
  for (double fill : fills) {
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
  auto worker = [&]() {
    for (int index = next++; index < total; index = next++) {
      const int f = index / options.episodes;
      const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(index % options.episodes);
      const dynamics::TankerModel& model = models[f];
      Rng rng(seed);
      const dynamics::TankerState initial =
          options.initial_state_from_config
              ? base.initial_state
              : dynamics::SampleDockingInitialState(base.scenario, model.orbit.mean_motion, &rng);
      mpc::MpcDockingController controller(base.mpc, base.attitude, base.scenario, model);
      HistoryWriter history(&controller);
      EpisodeRecord& record = records[index];
      record.fill = fills[f];
      record.result = dynamics::RunDockingEpisode(model, base.scenario, &controller, initial, seed,
                                                  write_history ? &history : nullptr);
      record.planner = controller.planner().stats();
      if (write_history) histories[index] = history.csv();
      const int finished = ++done;
      std::lock_guard<std::mutex> lock(print_mutex);
      if (total <= 20 || finished % std::max(1, total / 10) == 0 || finished == total) {
        std::fprintf(stderr, "dock: %d/%d episodes (fill %.0f %%, seed %llu: %s in %.0f s)\n",
                     finished, total, 100.0 * fills[f], static_cast<unsigned long long>(seed),
                     record.result.success ? "docked" : "failed", record.result.time_to_dock);
      }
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

  // Per-episode table.
  std::string csv =
      "fill,seed,success,docked,violated,non_finite,time_to_dock_s,position_error_m,speed_m_s,"
      "attitude_error_deg,rate_deg_s,control_effort_N_s,slosh_force_rms_N,slosh_torque_rms_N_m,"
      "peak_zone_violation_m,peak_keep_out_violation_m,peak_speed_violation_m_s,plans,qp_failures,"
      "mean_qp_iterations,mean_qp_ms,max_slack,wall_time_s\n";
  for (const EpisodeRecord& r : records) {
    const auto& e = r.result;
    const double solves = std::max(1, r.planner.qp_solves);
    csv += fmt::format(
        "{},{},{:d},{:d},{:d},{:d},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
        "{:.6g},{:.6g},{},{},{:.4g},{:.4g},{:.4g},{:.4g}\n",
        r.fill, e.seed, e.success, e.docked, e.violated, e.non_finite, e.time_to_dock,
        e.final_errors.position, e.final_errors.speed, e.final_errors.attitude / kDegree,
        e.final_errors.rate / kDegree, e.control_effort, e.slosh_force_rms, e.slosh_torque_rms,
        e.peak_violation.zone, e.peak_violation.keep_out, e.peak_violation.speed, r.planner.plans,
        r.planner.failures, r.planner.total_iterations / solves,
        1e3 * r.planner.total_solve_time_s / solves, r.planner.max_slack, e.wall_time_s);
  }

  // Aggregates per fill (means +- sample standard deviations over all episodes).
  nlohmann::json summary;
  summary["controller"] = options.controller;
  summary["config"] = options.config_path;
  summary["episodes_per_fill"] = options.episodes;
  summary["first_seed"] = options.seed;
  std::string table =
      "| fill | success | position error (m) | attitude error (deg) | control effort (N s) | "
      "time to dock (s) | slosh force RMS last 100 s (N) | peak violation | constraint-violating episodes |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t f = 0; f < fills.size(); ++f) {
    std::vector<double> position, attitude, effort, time, slosh, torque, wall;
    int successes = 0, violating = 0;
    double peak = 0.0;
    for (int i = 0; i < options.episodes; ++i) {
      const dynamics::DockingEpisodeResult& e = records[f * options.episodes + i].result;
      successes += e.success ? 1 : 0;
      violating += e.violated ? 1 : 0;
      peak = std::max(peak, e.peak_violation.Max());
      position.push_back(e.final_errors.position);
      attitude.push_back(e.final_errors.attitude / kDegree);
      effort.push_back(e.control_effort);
      time.push_back(e.time_to_dock);
      slosh.push_back(e.slosh_force_rms);
      torque.push_back(e.slosh_torque_rms);
      wall.push_back(e.wall_time_s);
    }
    const double ratio = static_cast<double>(successes) / options.episodes;
    const Aggregate p = MeanStd(position), a = MeanStd(attitude), u = MeanStd(effort),
                    t = MeanStd(time), s = MeanStd(slosh), q = MeanStd(torque), w = MeanStd(wall);
    nlohmann::json entry = {{"fill", fills[f]},
                            {"success_ratio", ratio},
                            {"constraint_violating_episodes", violating},
                            {"peak_violation", peak},
                            {"position_error_m", {p.mean, p.stddev}},
                            {"attitude_error_deg", {a.mean, a.stddev}},
                            {"control_effort_N_s", {u.mean, u.stddev}},
                            {"time_to_dock_s", {t.mean, t.stddev}},
                            {"slosh_force_rms_N", {s.mean, s.stddev}},
                            {"slosh_torque_rms_N_m", {q.mean, q.stddev}},
                            {"wall_time_per_episode_s", {w.mean, w.stddev}}};
    summary["fills"].push_back(entry);
    table += fmt::format(
        "| {:.0f} % | {:.1f} % | {:.4f} +- {:.4f} | {:.3f} +- {:.3f} | {:.1f} +- {:.1f} | "
        "{:.0f} +- {:.0f} | {:.3f} +- {:.3f} | {:.3g} | {} |\n",
        100.0 * fills[f], 100.0 * ratio, p.mean, p.stddev, a.mean, a.stddev, u.mean, u.stddev,
        t.mean, t.stddev, s.mean, s.stddev, peak, violating);
  }
  WriteFileAtomically(options.out_dir + "/episodes.csv", csv);
  WriteFileAtomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(options.out_dir + "/table.md", table);
  WriteFileAtomically(options.out_dir + "/resolved_config.yaml", DockingSetupToYaml(base));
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
  command->add_option("--controller", options->controller, "controller: mpc")->capture_default_str();
  command->add_option("--config", options->config_path, "YAML config (vehicle, scenario, mpc, attitude)")
      ->capture_default_str();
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
