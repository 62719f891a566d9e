#include "cfd_replay.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "sloshdock/eval/csv_row.h"
#include "sloshdock/eval/data_paths.h"
#include "sloshdock/cfd/openfoam_output.h"
#include "sloshdock/cfd/openfoam_process.h"
#include "sloshdock/cfd/slosh_calibration.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

namespace sloshdock::cli {

using eval::CsvRow;
using eval::ShippedDataDirectory;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// Progress of the solver on stderr: simulated time, rate and ETA.
class SolverProgressLine {
 public:
  SolverProgressLine(double start, double end, bool quiet) : start_(start), end_(end), quiet_(quiet) {}
  void operator()(double t) {
    if (quiet_ || t <= last_ + 1e-3 * (end_ - start_)) return;
    last_ = t;
    const double wall = std::chrono::duration<double>(Clock::now() - began_).count();
    const double rate = wall > 0.0 ? (t - start_) / wall : 0.0;
    const double eta = rate > 0.0 ? (end_ - t) / rate : 0.0;
    std::fprintf(stderr, "\rcfd replay: %7.1f / %.0f s simulated (%5.1f %%), %.2f s per wall s, ETA %s   ",
                 t, end_, 100.0 * t / end_, rate,
                 eta > 90.0 ? fmt::format("{:.1f} min", eta / 60.0).c_str() : fmt::format("{:.0f} s", eta).c_str());
    std::fflush(stderr);
  }
  void Finish() {
    if (!quiet_ && last_ >= 0.0) std::fprintf(stderr, "\n");
  }

 private:
  double start_, end_;
  bool quiet_;
  double last_ = -1.0;
  Clock::time_point began_ = Clock::now();
};

std::string Identity(const CfdReplayOptions& o, const cfd::ReplayHistory& h, const cfd::CfdCaseSpec& spec,
                     double start) {
  return fmt::format("sloshdock cfd replay v1\nhistory {}\nconfig {}\nmesh {}\nstart {:.10g}\nduration {:.10g}\n"
                     "max_delta_t {:.10g}\ncheckpoint {:.10g}\ntable_step {:.10g}\nsample_interval {:.10g}\n",
                     h.history_sha, h.config_sha, cfd::ToString(o.mesh), start, spec.duration, spec.max_delta_t, spec.checkpoint_interval,
                     spec.table_step, spec.sample_interval);
}

// The mesh and the initial liquid of a new case (blockMesh, castellated snappyHexMesh, cell centres).
void BuildCase(const std::string& case_dir, const cfd::CfdCaseSpec& spec, const cfd::TankMotion& motion,
               bool quiet) {
  fs::remove_all(case_dir);
  cfd::WriteCaseFiles(case_dir, spec, motion);
  if (!quiet) std::fprintf(stderr, "cfd replay: meshing the tank (%s mesh)\n", cfd::ToString(spec.mesh));
  cfd::RunOpenFoam("blockMesh", {}, case_dir, case_dir + "/log.blockMesh", "the background mesh");
  cfd::RunOpenFoam("snappyHexMesh", {"-overwrite"}, case_dir, case_dir + "/log.snappyHexMesh", "the tank mesh");
  cfd::RunOpenFoam("postProcess", {"-func", "writeCellCentres", "-time", "0"}, case_dir,
                   case_dir + "/log.writeCellCentres", "the cell centres");
  const std::vector<Eigen::Vector3d> centres = cfd::ReadCellCentres(case_dir + "/0/C");
  // A failed castellation shows as a volume far from the sphere's.
  const double h = cfd::CellSize(spec);
  const double mesh_volume = centres.size() * h * h * h;
  const double sphere = 4.0 / 3.0 * M_PI * std::pow(spec.radius, 3);
  if (std::fabs(mesh_volume / sphere - 1.0) > 0.05) {
    throw InputError(fmt::format("the tank mesh failed: {} cells of {:.4g} m^3 against the sphere's {:.4g} m^3 "
                                 "(more than 5 % off); see {}/log.snappyHexMesh",
                                 centres.size(), mesh_volume, sphere, case_dir));
  }
  for (const char* name : {"C", "Cx", "Cy", "Cz"}) fs::remove(fs::path(case_dir) / "0" / name);
  cfd::WriteInitialLiquid(case_dir, spec, centres);
  WriteFileAtomically(case_dir + "/cell_centres.txt", [&] {
    std::string text;
    for (const Eigen::Vector3d& c : centres) text += fmt::format("{:.10g} {:.10g} {:.10g}\n", c.x(), c.y(), c.z());
    return text;
  }());
}

std::vector<Eigen::Vector3d> ReadSavedCentres(const std::string& case_dir) {
  std::stringstream in(ReadTextFile(case_dir + "/cell_centres.txt", "cell centres"));
  std::vector<Eigen::Vector3d> centres;
  Eigen::Vector3d c;
  while (in >> c.x() >> c.y() >> c.z()) centres.push_back(c);
  return centres;
}

// A time folder holding this (empty) file was written completely: by a solver segment that
// ended there (the file is written once the solver has exited).
constexpr const char* kCompleteMarker = "sloshdock_complete";

// The time folders of a case (named by a number, fields or not), by time.
std::vector<std::pair<double, fs::path>> TimeFolders(const std::string& case_dir) {
  std::vector<std::pair<double, fs::path>> folders;
  for (const auto& entry : fs::directory_iterator(case_dir)) {
    const std::string name = entry.path().filename().string();
    char* end = nullptr;
    const double t = std::strtod(name.c_str(), &end);
    if (entry.is_directory() && end != name.c_str() && *end == '\0') folders.push_back({t, entry.path()});
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

// Drops what a killed solver run left after the restart point: its time folders (maybe half
// written) and its function-object files (postProcessing/<object>/<start>/ for starts at or
// after the restart point: the solver writes beside rather than over them), so that the next
// run writes them again from the restart point.
void DropOutputsAfter(const std::string& case_dir, double restart) {
  for (const auto& [t, folder] : TimeFolders(case_dir)) {
    if (t > restart + 1e-9) fs::remove_all(folder);
  }
  const fs::path post = fs::path(case_dir) / "postProcessing";
  if (!fs::is_directory(post)) return;
  for (const auto& object : fs::directory_iterator(post)) {
    if (!object.is_directory()) continue;
    for (const auto& [t, folder] : TimeFolders(object.path().string())) {
      if (t >= restart - 1e-9) fs::remove_all(folder);
    }
  }
}

std::vector<double> ParseTimes(const std::string& text, double duration) {
  std::vector<double> times;
  if (text.empty()) {
    for (int i = 0; i < 6; ++i) times.push_back(std::round(duration * i / 5.0));
    return times;
  }
  std::stringstream in(text);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    double t = 0.0;
    try {
      t = std::stod(cell);
    } catch (const std::exception&) {
      throw InputError("option '--snapshot-times': '" + cell + "' is not a number");
    }
    RequireInRange("option '--snapshot-times' value", t, 0.0, duration);
    times.push_back(t);
  }
  return times;
}

}  // namespace

CfdReplayResult RunCfdReplay(const CfdReplayOptions& o) {
  CfdReplayResult result;
  result.history = cfd::ReadReplayHistory(o.run_dir);
  const cfd::ReplayHistory& history = result.history;
  const dynamics::TankerModel model = dynamics::BuildTankerModel(history.tanker);
  const dynamics::SloshSpec& tank = history.tanker.slosh;
  if (tank.model != dynamics::SloshModelKind::kCoupled) {
    throw InputError("the run's tank.slosh_model is '" + std::string(dynamics::ToString(tank.model)) +
                     "': a replay compares the coupled pendulum model with CFD");
  }
  // The calibrated table, read and checked before any CFD work.
  std::optional<dynamics::SpherePendulumTable> calibrated_table;
  if (!o.calibrated_table.empty()) {
    calibrated_table = dynamics::SpherePendulumTable::LoadFile(o.calibrated_table);
    if (!calibrated_table->has_damping_ratio()) {
      throw InputError("option '--calibrated' = '" + o.calibrated_table + "' has no damping_ratio column");
    }
  }

  // The replayed window: rows [first, last].
  const double first_time = history.rows.front().time, last_time = history.rows.back().time;
  const double start = o.start < 0.0 ? first_time : o.start;
  RequireInRange("option '--start'", start, first_time, last_time - 2.0 * history.control_step);
  const int first = static_cast<int>(std::lround((start - first_time) / history.control_step));
  const double end = o.duration < 0.0 ? last_time : history.rows[first].time + o.duration;
  RequireInRange("option '--duration'", end - history.rows[first].time, 2.0 * history.control_step,
                 last_time - history.rows[first].time);
  const int last = static_cast<int>(std::lround((end - first_time) / history.control_step));
  const cfd::TankMotion motion(history, model, first, last);
  result.first_row = first;
  result.last_row = last;
  result.start = motion.start_time();
  result.end = motion.end_time();
  result.liquid_mass = model.slosh.liquid_mass;
  result.initial_direction = history.rows[first].pendulum_direction_body;

  cfd::CfdCaseSpec spec;
  spec.mesh = o.mesh;
  spec.radius = tank.radius;
  spec.fill = tank.fill;
  spec.liquid_density = tank.liquid_density;
  spec.liquid_viscosity = tank.liquid_viscosity;
  spec.surface_tension = tank.surface_tension;
  spec.duration = result.end - result.start;
  spec.max_delta_t = o.max_delta_t > 0.0 ? o.max_delta_t : (o.mesh == cfd::CfdMesh::kCoarse ? 0.1 : 0.05);
  RequireInRange("option '--max-delta-t'", spec.max_delta_t, 1e-4, 1.0);
  spec.checkpoint_interval =
      o.checkpoint_interval > 0.0 ? o.checkpoint_interval : std::max(10.0, std::round(spec.duration / 30.0));
  RequireInRange("option '--checkpoint-interval'", spec.checkpoint_interval, 0.1, 1e6);
  spec.liquid_direction_body = result.initial_direction;
  const std::vector<double> snapshot_times = ParseTimes(o.snapshot_times, spec.duration);
  cfd::RequireOpenFoam();

  // Outputs of an earlier call go first: nothing stale may look complete.
  CreateDirectories(o.out_dir);
  for (const char* name : {"comparison.csv", "summary.json", "comparison.png", "comparison.svg"}) {
    fs::remove(fs::path(o.out_dir) / name);
  }
  fs::remove_all(fs::path(o.out_dir) / "snapshots");

  // The case: resumed when it is this replay's, built afresh when absent or half-built.
  const std::string case_dir = o.out_dir + "/case";
  const std::string identity = Identity(o, history, spec, result.start);
  const std::string identity_path = case_dir + "/sloshdock_replay.txt";
  bool resume = false;
  if (fs::exists(identity_path)) {
    if (ReadTextFile(identity_path, "replay identity") != identity) {
      throw InputError("'" + case_dir + "' holds the CFD case of another run or other settings: remove it "
                       "or give another --out");
    }
    resume = true;
  } else if (fs::exists(case_dir)) {
    if (!o.quiet) std::fprintf(stderr, "cfd replay: '%s' is a half-built case: building it again\n", case_dir.c_str());
  }
  if (!resume) {
    BuildCase(case_dir, spec, motion, o.quiet);
    WriteFileAtomically(identity_path, identity);
  }
  const std::vector<Eigen::Vector3d> centres = ReadSavedCentres(case_dir);
  const std::vector<int> slice = cfd::SliceCells(spec, centres);

  // The solver, from the latest restart point, in segments of one checkpoint interval: each
  // segment is one interFoam run from a restart point to the next, whose time folder is then
  // marked complete. An uninterrupted replay thus restarts at the same points as a killed and
  // resumed one, and both compute the same bits (a solver run carried on in memory past a
  // restart point differs from one restarted there in the last bits).
  double restart = 0.0;
  for (const auto& [t, folder] : TimeFolders(case_dir)) {
    if (t > 0.0 && fs::exists(folder / kCompleteMarker) && fs::exists(folder / "U")) restart = t;
  }
  DropOutputsAfter(case_dir, restart);
  const auto began = Clock::now();
  if (restart < spec.duration - 1e-6) {
    if (restart > 0.0 && !o.quiet) std::fprintf(stderr, "cfd replay: resuming at t = %.4g s\n", restart);
    SolverProgressLine progress(0.0, spec.duration, o.quiet);
    try {
      for (double from = restart; from < spec.duration - 1e-6;) {
        const double to = std::min(spec.duration, (std::floor(from / spec.checkpoint_interval + 1e-6) + 1.0) *
                                                      spec.checkpoint_interval);
        // A restart drops meshPhi: v1912 would read the moving mesh's face fluxes as fluid
        // fluxes and lose ~6 % of the liquid in the first step.
        if (from > 0.0) fs::remove(fs::path(cfd::WrittenTimeFolder(case_dir, from)) / "meshPhi");
        // The slice probes where their cells are at the restart time (they then follow the cells).
        const cfd::TankKinematics k = motion.At(result.start + from);
        std::vector<Eigen::Vector3d> probes;
        for (int c : slice) probes.push_back(k.position_cfd + k.body_to_cfd * centres[c]);
        // The segment writes its fields at its end (the write interval is measured from its start).
        cfd::CfdCaseSpec segment = spec;
        segment.duration = to;
        segment.checkpoint_interval = to - from;
        cfd::WriteControlDict(case_dir, segment, probes);
        cfd::RunOpenFoam("interFoam", {}, case_dir, fmt::format("{}/log.interFoam.{:g}", case_dir, from),
                         "the CFD solver", [&](double t) { progress(t); });
        const std::string folder = cfd::WrittenTimeFolder(case_dir, to);
        if (folder.empty() || !fs::exists(fs::path(folder) / "U")) {
          throw InputError(fmt::format("the CFD solver wrote no fields at t = {:g} s in '{}'; see its log "
                                       "log.interFoam.{:g}", to, case_dir, from));
        }
        WriteFileAtomically(folder + "/" + kCompleteMarker, "");
        // The restart point before this segment's is no longer needed (as purgeWrite 2).
        for (const auto& [t, old] : TimeFolders(case_dir)) {
          if (t > 0.0 && t < from - 1e-9) fs::remove_all(old);
        }
        from = to;
      }
    } catch (...) {
      progress.Finish();
      throw;
    }
    progress.Finish();
  }
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - began).count();
  // The solver's wall time over every call that ran it (a resumed replay adds its part).
  const std::string solver_time_path = case_dir + "/solver_wall_time_s.txt";
  double solver_time = fs::exists(solver_time_path)
                           ? std::atof(ReadTextFile(solver_time_path, "solver wall time").c_str())
                           : 0.0;
  if (restart < spec.duration - 1e-6) {
    solver_time += result.wall_time_s;
    WriteFileAtomically(solver_time_path, fmt::format("{:.3f}\n", solver_time));
  }

  // Loads: CFD and the pendulum models on the same grid.
  const std::vector<cfd::WallLoadSample> wall = cfd::ReadWallLoads(case_dir);
  result.sample_step = o.sample_step > 0.0 ? o.sample_step : history.control_step;
  result.times = cfd::SampleTimes(result.start, result.end, result.sample_step);
  result.cfd_loads =
      cfd::CfdLoadsInBody(wall, motion, model.tank_offset, result.liquid_mass, result.times, result.sample_step);
  const cfd::PendulumParameters params = cfd::PendulumParametersOf(model);
  const std::vector<cfd::LiquidLoads> pendulum = cfd::PendulumWindowMeans(
      motion, params, result.initial_direction, Eigen::Vector3d::Zero(), result.times, result.sample_step);
  result.model = cfd::CompareLoads(result.cfd_loads, pendulum);
  std::vector<cfd::LiquidLoads> calibrated;
  if (calibrated_table) {
    const dynamics::SpherePendulumTable& table = *calibrated_table;
    cfd::PendulumTank pendulum_tank{model.slosh.liquid_mass, tank.radius, model.slosh.reference_acceleration,
                                    model.tank_offset};
    calibrated = cfd::PendulumWindowMeans(
        motion,
        cfd::ToPendulumParameters(pendulum_tank, table.SloshMassFraction(tank.fill), table.LengthOverRadius(tank.fill),
                                  table.DampingRatio(tank.fill), table.DampingExponent(tank.fill),
                                  table.QuadraticDamping(tank.fill)),
        result.initial_direction, Eigen::Vector3d::Zero(), result.times, result.sample_step);
    result.calibrated = cfd::CompareLoads(result.cfd_loads, calibrated);
    result.has_calibrated = true;
  }

  // Liquid volume: conserved by the solver (a check of the run).
  const std::vector<cfd::TimeValue> volume = cfd::ReadLiquidVolume(case_dir);
  double volume_drift = 0.0;
  for (const cfd::TimeValue& v : volume) volume_drift = std::max(volume_drift, std::fabs(v.value / volume.front().value - 1.0));

  // comparison.csv
  std::string csv = "time,accel_x,accel_y,accel_z,cfd_fx,cfd_fy,cfd_fz,cfd_mx,cfd_my,cfd_mz,model_fx,model_fy,"
                    "model_fz,model_mx,model_my,model_mz,cfd_slosh_fx,cfd_slosh_fy,cfd_slosh_fz,model_slosh_fx,"
                    "model_slosh_fy,model_slosh_fz";
  if (result.has_calibrated) {
    csv += ",calibrated_fx,calibrated_fy,calibrated_fz,calibrated_mx,calibrated_my,calibrated_mz,"
           "calibrated_slosh_fx,calibrated_slosh_fy,calibrated_slosh_fz";
  }
  csv += "\n";
  for (std::size_t i = 0; i < result.times.size(); ++i) {
    CsvRow row(&csv);
    const cfd::LiquidLoads& c = result.cfd_loads[i];
    const cfd::LiquidLoads& m = pendulum[i];
    row.Add(result.times[i] - result.start).AddAll(c.accel).AddAll(c.force).AddAll(c.torque).AddAll(m.force);
    row.AddAll(m.torque).AddAll(c.slosh_force).AddAll(m.slosh_force);
    if (result.has_calibrated) row.AddAll(calibrated[i].force).AddAll(calibrated[i].torque).AddAll(calibrated[i].slosh_force);
  }

  // Snapshots: the slice's volume fraction at the sampled times, with the apparent acceleration.
  const cfd::SliceSamples samples = cfd::ReadSliceSamples(case_dir);
  std::string slice_csv = "time,u,v,alpha,accel_u,accel_v\n";
  nlohmann::json sampled = nlohmann::json::array();
  for (std::size_t s = 0; s < samples.times.size(); ++s) {
    if (samples.alpha[s].size() != slice.size()) {
      throw InputError("the slice samples of '" + case_dir + "' have " + std::to_string(samples.alpha[s].size()) +
                       " probes, not the " + std::to_string(slice.size()) + " slice cells");
    }
    const double t = samples.times[s];
    if (t > spec.duration + 1e-6) continue;
    const Eigen::Vector3d apparent = -motion.At(result.start + t).accel_body;
    sampled.push_back(t);
    for (std::size_t c = 0; c < slice.size(); ++c) {
      CsvRow row(&slice_csv);
      row.Add(t).Add(centres[slice[c]].x()).Add(centres[slice[c]].y()).Add(samples.alpha[s][c]);
      row.Add(apparent.x()).Add(apparent.y());
    }
  }

  auto metrics_json = [](const cfd::LoadsErrorMetrics& m) {
    return nlohmann::json{{"force_rms_error", m.force_rms_error},
                          {"cfd_slosh_force_rms", m.force_rms_cfd_slosh},
                          {"relative_force_error", m.relative_force_error},
                          {"slosh_force_correlation", m.slosh_force_correlation},
                          {"torque_rms_error", m.torque_rms_error},
                          {"cfd_torque_rms", m.torque_rms_cfd},
                          {"samples", m.samples}};
  };
  nlohmann::json summary = {
      {"run", o.run_dir},
      {"fill", tank.fill},
      {"radius", tank.radius},
      {"liquid_mass", result.liquid_mass},
      {"mesh", cfd::ToString(o.mesh)},
      {"cells", centres.size()},
      {"start", result.start},
      {"duration", spec.duration},
      {"max_delta_t", spec.max_delta_t},
      {"wall_time_s", result.wall_time_s},
      {"solver_wall_time_s", solver_time},
      {"resumed_from", restart},
      {"liquid_volume_drift", volume_drift},
      {"model_parameters",
       {{"slosh_mass_fraction", model.slosh.slosh_mass / model.slosh.liquid_mass},
        {"length_over_radius", model.slosh.pendulum_length / tank.radius},
        {"damping_ratio", model.slosh.damping_ratio}}},
      {"metrics", {{"model", metrics_json(result.model)}}},
      {"note", "forces: whole liquid on the tank, body axes; torques about the dry CoM; the slosh part adds "
               "m_L a_c (beyond a rigid liquid); the stair-stepped CFD wall adds a spurious torque about the "
               "tank centre, so trust forces more than torques"}};
  if (result.has_calibrated) {
    summary["metrics"]["calibrated"] = metrics_json(result.calibrated);
    summary["calibrated_table"] = o.calibrated_table;
  }
  nlohmann::json slice_json = {{"plane", "xy"},
                               {"axes", {"x_body", "y_body"}},
                               {"cell_size", cfd::CellSize(spec)},
                               {"radius", tank.radius},
                               {"fill", tank.fill},
                               {"times", sampled},
                               {"label", o.label.empty() ? fmt::format("{:.0f} % fill, {}", 100.0 * tank.fill, o.run_dir)
                                                         : o.label}};
  CreateDirectories(o.out_dir + "/snapshots");
  WriteFileAtomically(o.out_dir + "/snapshots/slice_alpha.csv", slice_csv);
  WriteFileAtomically(o.out_dir + "/snapshots/slice.json", slice_json.dump(2) + "\n");
  WriteFileAtomically(o.out_dir + "/comparison.csv", csv);
  // summary.json last: its presence marks a complete replay.
  WriteFileAtomically(o.out_dir + "/summary.json", summary.dump(2) + "\n");

  // Figures (matplotlib): the comparison and the snapshots.
  if (o.figures) {
    const std::string script = ShippedDataDirectory() + "/tools/cfd_figures.py";
    std::string times;
    for (double t : snapshot_times) times += (times.empty() ? "" : ",") + fmt::format("{:g}", t);
    for (const std::string& args : {"compare '" + o.out_dir + "'", "snapshots '" + o.out_dir + "' --times " + times}) {
      const std::string command = "/usr/bin/python3 '" + script + "' " + args + " > /dev/null";
      if (std::system(command.c_str()) != 0) {
        throw InputError("tools/cfd_figures.py failed on '" + o.out_dir + "' (its message is above); the "
                         "data files are complete");
      }
    }
  }
  return result;
}

}  // namespace sloshdock::cli
