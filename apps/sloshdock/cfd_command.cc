// `sloshdock cfd replay` and `sloshdock cfd calibrate`: the pendulum slosh model against
// OpenFOAM's interFoam on flown trajectories, and its calibration.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cfd_replay.h"
#include "commands.h"
#include "sloshdock/eval/data_paths.h"
#include "sloshdock/eval/docking_method.h"
#include "sloshdock/cfd/openfoam_process.h"
#include "sloshdock/cfd/slosh_calibration.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/common/parallel_items.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/slosh/slosh_damping.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"

namespace sloshdock::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct CalibrateOptions {
  std::string out_dir = "out/cfd_calibrate";
  std::string fills = "0.1,0.3,0.5,0.7,0.9";
  int replays = 2;
  double duration = -1.0;  // [s]; < 0 = 120 s of thrust, or the whole docking episode
  std::string mesh = "coarse";
  std::uint64_t seed = 1;
  int jobs = 2;
  std::string excitation = "thrust";  // thrust | docking
  std::string damping_law = "viscous";  // viscous | quadratic | power | power-quadratic (ParseDampingLaw)
  bool quiet = false;
};

enum class Excitation {
  kThrust,   // open-loop forward-thrust sequences
  kDocking,  // MPC-only docking episodes: burns along every axis, braking, slews and coasts
};

Excitation ParseExcitation(const std::string& text) {
  if (text == "thrust") return Excitation::kThrust;
  if (text == "docking") return Excitation::kDocking;
  throw InputError("option '--excitation' = '" + text + "' is not allowed: allowed thrust, docking");
}

// The extra damping parameters a --damping-law fits beside m1, L1 and zeta.
cfd::PendulumFitForm ParseDampingLaw(const std::string& text) {
  if (text == "viscous") return {false, false};
  if (text == "power") return {true, false};
  if (text == "quadratic") return {false, true};
  if (text == "power-quadratic") return {true, true};
  throw InputError("option '--damping-law' = '" + text +
                   "' is not allowed: allowed viscous, power, quadratic, power-quadratic");
}

// A simulate config of an open-loop excitation run: bang-bang thrust segments of 4-15 s, forward
// (body +x) at 0.25-1 of the limit and sideways at up to a quarter of it, and small torques, from rest
// with the liquid settled aft (-x body). The thrust keeps the liquid on one side of the tank: a
// reversal flips the pendulum through its inverted position, where model and CFD diverge for
// reasons that are not the model's parameters.
std::string ExcitationConfig(double fill, double duration, std::uint64_t seed) {
  Rng rng(seed);
  std::string commands;
  for (double t = 0.0; t < duration - 1e-9;) {
    const double length = std::min(std::round(rng.Uniform(4.0, 15.0)), duration - t);
    double action[6];
    action[0] = 0.25 * (1.0 + std::min(std::floor(rng.Uniform(0.0, 4.0)), 3.0));
    for (int a = 1; a < 3; ++a) action[a] = 0.125 * (std::min(std::floor(rng.Uniform(0.0, 5.0)), 4.0) - 2.0);
    for (int a = 3; a < 6; ++a) action[a] = rng.Uniform() < 0.3 ? rng.Uniform(-0.02, 0.02) : 0.0;
    commands += fmt::format("  - {{start: {:g}, end: {:g}, action: [{:.3f}, {:.3f}, {:.3f}, {:.4f}, {:.4f}, {:.4f}]}}\n",
                            t, t + length, action[0], action[1], action[2], action[3], action[4], action[5]);
    t += length;
  }
  return fmt::format(
      "# Excitation run of `sloshdock cfd calibrate` (seed {}).\nvehicle: tanker\ntank:\n  fill: {:.6g}\n"
      "simulation:\n  duration: {:g}\ninitial_state:\n  position: [0.0, -60.0, 0.0]\n"
      "  attitude_axis_angle_deg: [0, 0, 1, 90]\n  pendulum_direction: [-1, 0, 0]\ncommands:\n{}",
      seed, fill, duration, commands);
}

// Runs this program with `arguments` (already quoted) and `--out out_dir`, its output in
// out_dir.log; the run goes to out_dir.tmp first, so a cut run never looks complete.
void RunSelf(const std::string& arguments, const std::string& out_dir) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string command = "'" + self.string() + "' " + arguments + " --out '" + out_dir + ".tmp' > '" + out_dir +
                              ".log' 2>&1";
  CreateDirectories(fs::path(out_dir).parent_path().string());
  fs::remove_all(out_dir + ".tmp");
  if (std::system(command.c_str()) != 0) {
    throw InputError("the excitation run `sloshdock " + arguments + "` failed; see " + out_dir + ".log");
  }
  fs::remove_all(out_dir);
  fs::rename(out_dir + ".tmp", out_dir);
}

// The episode run of a docking excitation: MPC-only on the SP-106 pendulum (the model the
// controllers flew before the CFD-calibrated table became the default), the episode's history
// kept.
std::string DockingExcitationArguments(double fill, std::uint64_t seed) {
  return fmt::format("dock --controller mpc --fill {:g} --seed {} --episodes 1 --history --threads 1 --slosh-table '{}'",
                     fill, seed, ShippedDataDirectory() + "/configs/reference/sphere_pendulum_first_mode.csv");
}

void RunCalibrate(const CalibrateOptions& o) {
  const std::vector<double> fills = ParseFillList("--fills", o.fills, 0.5);
  RequireInRange("option '--replays'", o.replays, 1, 20);
  if (o.duration >= 0.0 || !std::isfinite(o.duration)) RequireInRange("option '--duration'", o.duration, 10.0, 3600.0);
  RequireInRange("option '--jobs'", o.jobs, 1, 64);
  const Excitation excitation = ParseExcitation(o.excitation);
  const cfd::PendulumFitForm form = ParseDampingLaw(o.damping_law);
  // The table's optional columns are positional: a quadratic term needs the exponent column too.
  const bool exponent_column = form.damping_exponent || form.quadratic_damping;
  const std::string extra_columns =
      std::string(exponent_column ? ",damping_exponent" : "") + (form.quadratic_damping ? ",quadratic_damping" : "");
  const double thrust_duration = o.duration > 0.0 ? o.duration : 120.0;
  const cfd::CfdMesh mesh = cfd::ParseCfdMesh("--mesh", o.mesh);
  cfd::RequireOpenFoam();
  CreateDirectories(o.out_dir);
  for (const char* name : {"calibrated_slosh_table.csv", "calibration.json"}) fs::remove(fs::path(o.out_dir) / name);

  // The replays, over `jobs` threads (each runs its own interFoam process).
  struct Item {
    double fill = 0.0;
    int replay = 0;
    std::string dir;
    CfdReplayResult result;
  };
  std::vector<Item> items;
  for (double fill : fills) {
    for (int r = 0; r < o.replays; ++r) {
      Item item;
      item.fill = fill;
      item.replay = r;
      item.dir = fmt::format("{}/fill{:02.0f}/{}{}", o.out_dir, 100.0 * fill,
                             excitation == Excitation::kThrust ? "excitation" : "docking", r);
      items.push_back(item);
    }
  }
  int finished = 0;
  const auto began = Clock::now();
  ParallelItems work;
  work.count = static_cast<int>(items.size());
  work.threads = o.jobs;
  work.work = [&](int i) {
    Item& item = items[i];
    const std::uint64_t seed = o.seed * 1000003ull + static_cast<std::uint64_t>(std::lround(item.fill * 1000)) * 101 +
                               static_cast<std::uint64_t>(item.replay);
    CreateDirectories(item.dir);
    CfdReplayOptions replay;
    if (excitation == Excitation::kThrust) {
      WriteFileAtomically(item.dir + "/config.yaml", ExcitationConfig(item.fill, thrust_duration, seed));
      if (!fs::exists(item.dir + "/run/history.csv")) {
        RunSelf("simulate --config '" + item.dir + "/config.yaml'", item.dir + "/run");
      }
    } else {
      // Docking episodes of seeds seed, seed + 1, ... at every fill; --duration caps the replay.
      if (!fs::exists(item.dir + "/run/history.csv")) {
        RunSelf(DockingExcitationArguments(item.fill, o.seed + static_cast<std::uint64_t>(item.replay)),
                item.dir + "/run");
      }
      replay.duration = o.duration;  // < 0: the whole episode
    }
    replay.run_dir = item.dir + "/run";
    replay.out_dir = item.dir + "/cfd";
    replay.mesh = mesh;
    replay.figures = false;
    replay.quiet = true;
    item.result = RunCfdReplay(replay);
  };
  work.finished = [&](int i) {
    const Item& item = items[i];
    const int done = ++finished;
    if (o.quiet) return;
    const double wall = std::chrono::duration<double>(Clock::now() - began).count();
    std::fprintf(stderr, "cfd calibrate: %d/%zu replays (fill %.0f %%, excitation %d: model RMS force error %.3g N), "
                 "%.1f min, ETA %.1f min\n", done, items.size(), 100.0 * item.fill, item.replay,
                 item.result.model.force_rms_error, wall / 60.0, wall / done * (items.size() - done) / 60.0);
  };
  work.name = [&](int i) {
    return fmt::format("replay {} at fill {:.0f} % ({})", items[i].replay, 100.0 * items[i].fill, items[i].dir);
  };
  RunParallelItems(work);

  const std::string command_line =
      fmt::format("sloshdock cfd calibrate --excitation {} --damping-law {} --fills {} --replays {}{} --mesh {} --seed {} "
                  "--out {}",
                  o.excitation, o.damping_law, o.fills, o.replays,
                  o.duration > 0.0 ? fmt::format(" --duration {:g}", o.duration) : "", o.mesh, o.seed, o.out_dir);
  // The fit per fill, from the built-in table's values.
  const dynamics::SpherePendulumTable& builtin = dynamics::SpherePendulumTable::BuiltIn();
  std::string table = fmt::format(
      "# Calibrated first-mode pendulum of the spherical tank: m1/mL, L1/R and the damping ({} law) fitted by least\n"
      "# squares to OpenFOAM interFoam force histories ({} mesh, {} {} excitation replays per fill{}).\n"
      "# Made by: {}\n"
      "# Load it with tank.slosh_table: FILE (freq_param = R / L1, the fixed-tank pendulum's).\n"
      "fill_height,volume_fraction,freq_param,slosh_mass_fraction,pendulum_length_over_R,damping_ratio{}\n",
      o.damping_law, o.mesh, o.replays, o.excitation,
      excitation == Excitation::kThrust ? fmt::format(" of {:g} s", thrust_duration)
      : o.duration > 0.0                ? fmt::format(", the first {:g} s of MPC-only docking episodes of seeds {}-{}",
                                                      o.duration, o.seed, o.seed + o.replays - 1)
                                        : fmt::format(", MPC-only docking episodes of seeds {}-{}", o.seed,
                                                      o.seed + o.replays - 1),
      command_line, extra_columns);
  nlohmann::json rows = nlohmann::json::array();
  for (double fill : fills) {
    std::vector<cfd::CalibrationReplay> replays;
    std::vector<std::unique_ptr<cfd::TankMotion>> motions;
    dynamics::TankerModel model;
    double cfd_slosh_square_sum = 0.0;  // of the replays' CFD slosh force RMS
    for (const Item& item : items) {
      if (item.fill != fill) continue;
      cfd_slosh_square_sum += std::pow(item.result.model.force_rms_cfd_slosh, 2);
      model = dynamics::BuildTankerModel(item.result.history.tanker);
      motions.push_back(std::make_unique<cfd::TankMotion>(item.result.history, model, item.result.first_row,
                                                          item.result.last_row));
      replays.push_back({motions.back().get(), item.result.initial_direction, item.result.times,
                         item.result.cfd_loads, item.result.sample_step});
    }
    const double radius = model.spec.slosh.radius;
    const cfd::PendulumTank tank{model.slosh.liquid_mass, radius, model.slosh.reference_acceleration, model.tank_offset};
    cfd::PendulumFit start;
    start.slosh_mass_fraction = builtin.SloshMassFraction(fill);
    start.length_over_radius = builtin.LengthOverRadius(fill);
    start.damping_ratio = model.slosh.damping_ratio;
    start.force_rms_error = cfd::PendulumForceRmsError(replays, tank, start);
    const cfd::PendulumFit fit = cfd::FitPendulum(replays, tank, start, form);
    auto params = [](const cfd::PendulumFit& p) {
      return nlohmann::json{{"slosh_mass_fraction", p.slosh_mass_fraction},
                            {"length_over_radius", p.length_over_radius},
                            {"damping_ratio", p.damping_ratio},
                            {"damping_exponent", p.damping_exponent},
                            {"quadratic_damping", p.quadratic_damping},
                            {"force_rms_error", p.force_rms_error}};
    };
    rows.push_back({{"fill", fill}, {"default", params(start)}, {"calibrated", params(fit)},
                    {"iterations", fit.iterations},
                    {"cfd_slosh_force_rms", std::sqrt(cfd_slosh_square_sum / replays.size())}});
    table += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}{}\n",
                         dynamics::SphereFillHeight(1.0, fill) / 2.0, fill, 1.0 / fit.length_over_radius,
                         fit.slosh_mass_fraction, fit.length_over_radius, fit.damping_ratio,
                         (exponent_column ? fmt::format(",{:.6g}", fit.damping_exponent) : "") +
                             (form.quadratic_damping ? fmt::format(",{:.6g}", fit.quadratic_damping) : ""));
    if (!o.quiet) {
      std::printf("fill %3.0f %%: m1/mL %.3f -> %.3f, L1/R %.3f -> %.3f, zeta %.4f -> %.4f, damping exponent %.3f, "
                  "quadratic damping %.3f, RMS force error %.4g -> %.4g N\n",
                  100.0 * fill, start.slosh_mass_fraction, fit.slosh_mass_fraction, start.length_over_radius,
                  fit.length_over_radius, start.damping_ratio, fit.damping_ratio, fit.damping_exponent,
                  fit.quadratic_damping, start.force_rms_error, fit.force_rms_error);
    }
  }
  const nlohmann::json summary = {
      {"fills", fills}, {"rows", rows}, {"mesh", o.mesh}, {"replays", o.replays}, {"excitation", o.excitation},
      {"duration", excitation == Excitation::kThrust ? thrust_duration : o.duration},
      {"seed", o.seed},
      {"command", command_line},
      {"wall_time_s", std::chrono::duration<double>(Clock::now() - began).count()}};
  WriteFileAtomically(o.out_dir + "/calibration.json", summary.dump(2) + "\n");
  WriteFileAtomically(o.out_dir + "/calibrated_slosh_table.csv", table);
  const std::string script = ShippedDataDirectory() + "/tools/cfd_figures.py";
  const std::string command = "/usr/bin/python3 '" + script + "' calibration '" + o.out_dir + "' > /dev/null";
  if (std::system(command.c_str()) != 0) throw InputError("tools/cfd_figures.py calibration failed (its message is above)");
  std::printf("wrote %s/{calibrated_slosh_table.csv,calibration.json,calibration.png}\n", o.out_dir.c_str());
}

}  // namespace

void RegisterCfdCommand(CLI::App* app) {
  CLI::App* cfd = app->add_subcommand(
      "cfd", "High-fidelity slosh: replay flown trajectories through OpenFOAM's interFoam and calibrate the "
             "pendulum model (needs `bash scripts/setup --with-cfd`)");
  cfd->require_subcommand(1);

  auto replay = std::make_shared<CfdReplayOptions>();
  auto mesh = std::make_shared<std::string>("coarse");
  CLI::App* r = cfd->add_subcommand(
      "replay", "Replay one recorded episode (the --out folder of simulate or dock) through interFoam; writes "
                "case/, comparison.csv, summary.json, snapshots/ and figures; an interrupted run resumes");
  r->add_option("--run", replay->run_dir, "folder with history.csv and resolved_config.yaml")->required();
  r->add_option("--out", replay->out_dir, "output folder")->required();
  r->add_option("--mesh", *mesh, "coarse (25^3 background cube, 6 403 cells in a 0.5 m tank) or fine (49^3, 54 435 cells)");
  r->add_option("--start", replay->start, "episode time to start at [s] (default: the first row)");
  r->add_option("--duration", replay->duration, "seconds to replay (default: to the end)");
  r->add_option("--max-delta-t", replay->max_delta_t, "CFD time step limit [s] (default 0.1 coarse, 0.05 fine)");
  r->add_option("--checkpoint-interval", replay->checkpoint_interval,
                "simulated seconds between restart points (default: duration / 30, at least 10 s)");
  r->add_option("--calibrated", replay->calibrated_table, "a `cfd calibrate` table: compare its model too");
  r->add_option("--snapshot-times", replay->snapshot_times, "t1,t2,... [s from the start] of the snapshot figure");
  r->add_option("--label", replay->label, "title of the snapshot figure");
  r->add_flag("--no-figures", [replay](std::int64_t) { replay->figures = false; }, "skip the matplotlib figures");
  r->add_flag("--quiet", replay->quiet, "no progress on stderr");
  r->callback([replay, mesh]() {
    replay->mesh = cfd::ParseCfdMesh("--mesh", *mesh);
    const CfdReplayResult result = RunCfdReplay(*replay);
    std::printf("cfd replay of %s: %.0f s on the %s mesh, solver wall time %.1f min\n", replay->run_dir.c_str(),
                result.end - result.start, mesh->c_str(), result.wall_time_s / 60.0);
    auto print = [](const char* name, const cfd::LoadsErrorMetrics& m) {
      std::printf("  %-10s RMS force error %.4g N (%.1f %% of the CFD slosh force's %.4g N RMS), slosh force "
                  "correlation %.3f, RMS torque error %.4g N m\n",
                  name, m.force_rms_error, 100.0 * m.relative_force_error, m.force_rms_cfd_slosh,
                  m.slosh_force_correlation, m.torque_rms_error);
    };
    print("model", result.model);
    if (result.has_calibrated) print("calibrated", result.calibrated);
    std::printf("wrote %s/{comparison.csv,summary.json,snapshots/}\n", replay->out_dir.c_str());
  });

  auto calibrate = std::make_shared<CalibrateOptions>();
  CLI::App* c = cfd->add_subcommand(
      "calibrate", "Fit m1, L1 and the damping ratio per fill to interFoam replays of random-thrust excitation runs; "
                   "writes calibrated_slosh_table.csv (load with tank.slosh_table) and calibration.json");
  c->add_option("--out", calibrate->out_dir, "output folder (default out/cfd_calibrate); reruns resume");
  c->add_option("--fills", calibrate->fills, "fills (default 0.1,0.3,0.5,0.7,0.9)");
  c->add_option("--replays", calibrate->replays, "excitation runs per fill (default 2)");
  c->add_option("--excitation", calibrate->excitation,
                "thrust (open-loop forward-thrust sequences; default) or docking (MPC-only docking episodes of "
                "seeds --seed, --seed + 1, ...: burns on every axis, braking, slews and coasts)");
  c->add_option("--damping-law", calibrate->damping_law,
                "viscous (a constant hinge coefficient, default), power (c proportional to a^p, the exponent p "
                "fitted per fill as well), quadratic (plus a hinge torque q m1 L1^2 |w| w, q fitted) or "
                "power-quadratic (both)");
  c->add_option("--duration", calibrate->duration,
                "seconds per excitation run (default: 120 for thrust, the whole episode for docking)");
  c->add_option("--mesh", calibrate->mesh, "coarse or fine (default coarse)");
  c->add_option("--seed", calibrate->seed, "seed of the excitation sequences (default 1)");
  c->add_option("--jobs", calibrate->jobs, "replays run at once (default 2)");
  c->add_flag("--quiet", calibrate->quiet, "no progress on stderr");
  c->callback([calibrate]() { RunCalibrate(*calibrate); });
}

}  // namespace sloshdock::cli
