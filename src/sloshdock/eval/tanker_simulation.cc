// The tanker branch of `sloshdock simulate` (vehicle: tanker), and RunSimulation's dispatch.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/command_schedule.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/eval/csv_row.h"
#include "sloshdock/eval/simulation.h"

namespace sloshdock::eval {

namespace {

using dynamics::TankerModel;
using dynamics::TankerState;
using dynamics::TankerStepOutput;
using dynamics::TankerWrench;
using Clock = std::chrono::steady_clock;

constexpr double kDegree = M_PI / 180.0;

// Duration of the run [s] from `simulation.duration`, as a whole number of control steps.
int ReadStepCount(const ConfigNode& root, double control_step, double* duration) {
  *duration = 600.0;
  if (root.Has("simulation")) root.Child("simulation").Read("duration", duration);
  RequireInRange("simulation.duration", *duration, control_step, 1e7);
  const double steps = std::round(*duration / control_step);
  if (steps > 5e7) ThrowOutOfRange("simulation.duration / control_step", steps, "<= 5e7 steps");
  return static_cast<int>(steps);
}

std::string CsvHeader() {
  std::string header =
      "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,qx,qy,qz,q4,wx_body,wy_body,wz_body,"
      "pendulum_ux,pendulum_uy,pendulum_uz,pendulum_rel_rate_x,pendulum_rel_rate_y,"
      "pendulum_rel_rate_z,pendulum_deflection_deg,fs_x,fs_y,fs_z,taus_x,taus_y,taus_z,"
      "cmd_fx,cmd_fy,cmd_fz,cmd_mx,cmd_my,cmd_mz,real_fx,real_fy,real_fz,real_mx,real_my,"
      "real_mz,saturated";
  for (int i = 0; i < 12; ++i) header += fmt::format(",on_time_{}", i);
  header += ",impulse_total,momentum_x,momentum_y,momentum_z,ang_momentum_x,ang_momentum_y,"
            "ang_momentum_z,kinetic_energy\n";
  return header;
}

// One CSV row: the state at the end of a step and what the step did.
void AppendCsvRow(const TankerModel& model, const TankerState& s, const TankerStepOutput& out,
                  double impulse_total, std::string* csv) {
  const dynamics::TankerInvariants inv = dynamics::ComputeTankerInvariants(model, s);
  const Eigen::Vector3d rel = dynamics::PendulumRelativeRate(s);
  const double deflection =
      portable::Acos(std::clamp(-s.pendulum_direction_body.x(), -1.0, 1.0)) / kDegree;
  CsvRow row(csv);
  row.Add(s.time).AddAll(s.r_rsw).AddAll(s.v_rsw).AddAll(s.q_rsw_body.coeffs()).AddAll(s.w_body);
  row.AddAll(s.pendulum_direction_body).AddAll(rel).Add(deflection);
  row.AddAll(out.slosh_mean.force_body).AddAll(out.slosh_mean.torque_body);
  row.AddAll(out.pwm.commanded).AddAll(out.pwm.realised).Add(out.pwm.saturated);
  row.AddAll(out.pwm.on_time).Add(impulse_total);
  row.AddAll(inv.linear_momentum).AddAll(inv.angular_momentum).Add(inv.kinetic_energy);
}

nlohmann::json Vector3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The inputs of a tanker run, read and checked: spec, initial state, schedule, duration.
struct TankerInputs {
  dynamics::TankerSpec spec;
  TankerState state;
  dynamics::CommandSchedule schedule;
  double duration = 0.0;
  int steps = 0;
};

// Reads the inputs, then rejects unknown keys.
TankerInputs ReadTankerInputs(const std::string& config_path, const ConfigNode& root) {
  TankerInputs in;
  // (A relative tank.slosh_table is read from the config's folder.)
  dynamics::ReadTankerSpec(root, &in.spec, std::filesystem::path(config_path).parent_path().string());
  dynamics::ReadTankerInitialState(root, &in.state);
  in.schedule = dynamics::CommandSchedule::Read(root, "commands", 6);
  in.steps = ReadStepCount(root, in.spec.integrator.control_step, &in.duration);
  root.RequireAllKeysUsed();
  return in;
}

}  // namespace

SimulationOutput RunTankerSimulation(const std::string& config_path, const ConfigNode& root) {
  TankerInputs inputs = ReadTankerInputs(config_path, root);
  const dynamics::TankerSpec& spec = inputs.spec;
  TankerState& state = inputs.state;
  const dynamics::CommandSchedule& schedule = inputs.schedule;
  const int steps = inputs.steps;
  const TankerModel model = dynamics::BuildTankerModel(spec);

  // The run: one control step per scheduled command, history kept in memory.
  std::string csv = CsvHeader();
  csv.reserve(static_cast<std::size_t>(steps + 1) * 700);
  const dynamics::TankerInvariants start = dynamics::ComputeTankerInvariants(model, state);
  const Eigen::VectorXd limits = model.thrusters.wrench_limit;
  TankerStepOutput out;
  double impulse_total = 0.0, peak_slosh_force = 0.0, slosh_force_square_sum = 0.0;
  int saturated_steps = 0, substeps = 0, completed = 0;
  bool finite = true;
  const auto wall_start = Clock::now();
  int next_progress = 10;
  for (int k = 0; k < steps; ++k) {
    const TankerWrench command = schedule.WrenchAt(state.time, limits);
    dynamics::StepTanker(model, command, &state, &out);
    if (!out.state_finite) {
      finite = false;
      break;
    }
    ++completed;
    impulse_total += out.pwm.impulse;
    substeps += out.substeps;
    saturated_steps += out.pwm.saturated ? 1 : 0;
    peak_slosh_force = std::max(peak_slosh_force, out.slosh_mean.force_body.norm());
    slosh_force_square_sum += out.slosh_mean.force_body.squaredNorm();
    AppendCsvRow(model, state, out, impulse_total, &csv);
    // Progress on long runs, every 10 %.
    if (steps >= 100000 && 100 * (k + 1) >= next_progress * steps) {
      std::fprintf(stderr, "simulate: %d%% (%d of %d steps)\n", next_progress, k + 1, steps);
      next_progress += 10;
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();

  // Outputs: history, summary, resolved config, all written atomically.
  const dynamics::TankerInvariants end = dynamics::ComputeTankerInvariants(model, state);
  nlohmann::json summary;
  summary["vehicle"] = "tanker";
  summary["config"] = config_path;
  summary["status"] = finite ? "completed" : "non_finite_state";
  summary["steps"] = completed;
  summary["simulated_time_s"] = state.time;
  summary["rk4_substeps"] = substeps;
  summary["wall_time_s"] = wall;
  summary["substeps_per_second"] = wall > 0 ? substeps / wall : 0.0;
  summary["model"] = {{"mean_motion_rad_s", model.orbit.mean_motion},
                      {"total_mass_kg", model.total_mass},
                      {"liquid_mass_kg", model.slosh.liquid_mass},
                      {"fixed_liquid_mass_kg", model.slosh.fixed_mass},
                      {"slosh_mass_kg", model.slosh.slosh_mass},
                      {"pendulum_length_m", model.slosh.pendulum_length},
                      {"fill_height_m", model.slosh.fill_height},
                      {"damping_ratio", model.slosh.damping_ratio},
                      {"hinge_damping_N_m_s", model.slosh.hinge_damping},
                      {"damping_reference_acceleration_m_s2", model.slosh.reference_acceleration},
                      {"bond_number", model.slosh.bond_number},
                      {"slosh_model", dynamics::ToString(model.slosh.model)},
                      {"orbit_model", dynamics::ToString(model.orbit.kind)},
                      {"wrench_limit", std::vector<double>(limits.data(), limits.data() + 6)}};
  summary["final_state"] = {
      {"position_rsw_m", Vector3Json(state.r_rsw)},
      {"velocity_rsw_m_s", Vector3Json(state.v_rsw)},
      {"quaternion_rsw_body", {state.q_rsw_body.x(), state.q_rsw_body.y(), state.q_rsw_body.z(),
                               state.q_rsw_body.w()}},
      {"body_rate_deg_s", Vector3Json(state.w_body / kDegree)},
      {"pendulum_direction_body", Vector3Json(state.pendulum_direction_body)}};
  summary["control_effort_N_s"] = impulse_total;
  summary["saturated_steps"] = saturated_steps;
  summary["peak_slosh_force_N"] = peak_slosh_force;
  summary["rms_slosh_force_N"] = completed ? std::sqrt(slosh_force_square_sum / completed) : 0.0;
  summary["invariants_change"] = {
      {"linear_momentum", (end.linear_momentum - start.linear_momentum).norm()},
      {"angular_momentum", (end.angular_momentum - start.angular_momentum).norm()},
      {"kinetic_energy", end.kinetic_energy - start.kinetic_energy}};
  SimulationOutput output;
  output.history_csv = std::move(csv);
  output.summary = std::move(summary);
  output.resolved_config_yaml = "vehicle: tanker\n" + dynamics::TankerSpecToYaml(spec);

  output.report += fmt::format("simulate: tanker, {} slosh, fill {:.0f} %, {} steps of {:g} s ({:g} s simulated)\n",
                               dynamics::ToString(model.slosh.model), 100.0 * spec.slosh.fill, completed,
                               spec.integrator.control_step, state.time);
  output.report += fmt::format("  liquid {:.1f} kg (slosh mass {:.1f} kg on L1 = {:.3f} m, zeta {:.3f})\n",
                               model.slosh.liquid_mass, model.slosh.slosh_mass, model.slosh.pendulum_length,
                               model.slosh.damping_ratio);
  output.report += fmt::format("  final position [{:.3f}, {:.3f}, {:.3f}] m RSW, speed {:.4f} m/s\n", state.r_rsw.x(),
                               state.r_rsw.y(), state.r_rsw.z(), state.v_rsw.norm());
  output.report += fmt::format("  control effort {:.2f} N s, peak slosh force {:.3f} N, {} saturated steps\n",
                               impulse_total, peak_slosh_force, saturated_steps);
  output.report += fmt::format("  {} RK4 substeps in {:.3f} s wall ({:.3g} substeps/s)\n", substeps, wall,
                               wall > 0 ? substeps / wall : 0.0);
  if (!finite) {
    output.failure = "the state became non-finite at t = " + FormatNumber(state.time) +
                     " s; check the config's magnitudes (history up to that step was written)";
  }
  return output;
}

SimulationOutput RunSimulation(const std::string& config_path, const ConfigNode& root) {
  std::string vehicle = "tanker";
  root.ReadChoice("vehicle", {"tanker", "planar"}, &vehicle);
  return vehicle == "planar" ? RunPlanarSimulation(config_path, root) : RunTankerSimulation(config_path, root);
}

void CheckTankerSimulationConfig(const std::string& config_path, const ConfigNode& root) {
  const TankerInputs inputs = ReadTankerInputs(config_path, root);
  dynamics::BuildTankerModel(inputs.spec);
}

void CheckSimulationConfig(const std::string& config_path, const ConfigNode& root) {
  std::string vehicle = "tanker";
  root.ReadChoice("vehicle", {"tanker", "planar"}, &vehicle);
  if (vehicle == "planar") {
    CheckPlanarSimulationConfig(config_path, root);
  } else {
    CheckTankerSimulationConfig(config_path, root);
  }
}

}  // namespace sloshdock::eval
