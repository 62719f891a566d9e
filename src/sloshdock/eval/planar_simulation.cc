// The planar-platform branch of `sloshdock simulate` (vehicle: planar).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "sloshdock/common/file_io.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/command_schedule.h"
#include "sloshdock/dynamics/planar/planar_platform_config.h"
#include "sloshdock/dynamics/planar/planar_platform_yaml.h"
#include "sloshdock/eval/csv_row.h"
#include "sloshdock/eval/simulation.h"

namespace sloshdock::eval {

namespace {

using dynamics::PlanarPlatformModel;
using dynamics::PlanarPlatformState;
using dynamics::PlanarStepOutput;

constexpr double kDegree = M_PI / 180.0;

std::string PlanarCsvHeader() {
  std::string header =
      "time,x,y,theta_deg,vx,vy,omega_deg_s,meas_x,meas_y,meas_theta_deg,meas_vx,meas_vy,"
      "meas_omega_deg_s,cmd_fx,cmd_fy,cmd_mz,real_fx,real_fy,real_mz,saturated";
  for (int i = 0; i < 8; ++i) header += fmt::format(",on_time_{}", i);
  header += ",impulse_total,stable,on_floor\n";
  return header;
}

// The inputs of a planar run, read and checked: platform spec, simulation settings, initial
// state, schedule.
struct PlanarInputs {
  dynamics::PlanarPlatformSpec spec;
  double duration = 60.0;
  int seed = 1;
  dynamics::PlanarVector x0 = dynamics::PlanarVector::Zero();
  dynamics::CommandSchedule schedule;
};

// Reads the inputs, then rejects unknown keys.
PlanarInputs ReadPlanarInputs(const ConfigNode& root) {
  PlanarInputs in;
  dynamics::ReadPlanarPlatformSpec(root, &in.spec);
  if (root.Has("simulation")) {
    const ConfigNode simulation = root.Child("simulation");
    simulation.Read("duration", &in.duration);
    simulation.Read("seed", &in.seed);
    std::string actuation = dynamics::ToString(in.spec.actuation);
    simulation.ReadChoice("actuation", {"thrusters", "ideal"}, &actuation);
    in.spec.actuation = dynamics::ParsePlanarActuation(simulation.PathOf("actuation"), actuation);
  }
  RequireInRange("simulation.duration", in.duration, in.spec.control_step, 1e6);
  RequireInRange("simulation.seed", in.seed, 0, 2147483647);
  dynamics::ReadPlanarInitialState(root, in.spec, &in.x0);
  in.schedule = dynamics::CommandSchedule::Read(root, "commands", 3);
  root.RequireAllKeysUsed();
  return in;
}

}  // namespace

void CheckPlanarSimulationConfig(const std::string&, const ConfigNode& root) {
  const PlanarInputs inputs = ReadPlanarInputs(root);
  const PlanarPlatformModel model(inputs.spec);
}

SimulationOutput RunPlanarSimulation(const std::string& config_path, const ConfigNode& root) {
  const PlanarInputs inputs = ReadPlanarInputs(root);
  const dynamics::PlanarPlatformSpec& spec = inputs.spec;
  const double duration = inputs.duration;
  const int seed = inputs.seed;
  const dynamics::PlanarVector& x0 = inputs.x0;
  const dynamics::CommandSchedule& schedule = inputs.schedule;
  const PlanarPlatformModel model(spec);

  // The run, with the lab's measurement drawn every control step as a controller would see it.
  Rng rng(static_cast<std::uint64_t>(seed));
  PlanarPlatformState state;
  dynamics::ResetPlanarPlatformState(model, x0, &rng, &state);
  const int steps = static_cast<int>(std::round(duration / spec.control_step));
  const Eigen::VectorXd limits = model.layout().wrench_limit;
  std::string csv = PlanarCsvHeader();
  PlanarStepOutput out;
  dynamics::PlanarMeasurement measurement;
  double impulse_total = 0.0;
  int saturated_steps = 0, substeps = 0, stable_steps = 0, completed = 0;
  bool left_floor = false;
  const auto wall_start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    dynamics::MeasurePlanarPlatform(model, state, &rng, &measurement);
    const Eigen::Vector3d command = schedule.WrenchAt(state.time, limits);
    dynamics::StepPlanarPlatform(model, command, &state, &out);
    if (out.non_finite) break;
    ++completed;
    impulse_total += out.impulse;
    substeps += out.substeps;
    saturated_steps += out.saturated ? 1 : 0;
    const bool stable = dynamics::IsPlanarStable(model, state.x);
    const bool on_floor = dynamics::IsOnFloor(model, state.x);
    stable_steps += stable ? 1 : 0;
    left_floor = left_floor || !on_floor;

    CsvRow row(&csv);
    row.Add(state.time).Add(state.x(0)).Add(state.x(1)).Add(state.x(2) / kDegree);
    row.Add(state.x(3)).Add(state.x(4)).Add(state.x(5) / kDegree);
    row.Add(measurement.pose(0)).Add(measurement.pose(1)).Add(measurement.pose(2) / kDegree);
    row.Add(measurement.velocity(0)).Add(measurement.velocity(1));
    row.Add(measurement.velocity(2) / kDegree);
    row.AddAll(out.commanded_wrench_body).AddAll(out.realised_wrench_body).Add(out.saturated);
    row.AddAll(out.on_time).Add(impulse_total).Add(stable).Add(on_floor);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // Outputs.
  nlohmann::json summary;
  summary["vehicle"] = "planar";
  summary["config"] = config_path;
  summary["status"] = out.non_finite ? "non_finite_state" : "completed";
  summary["steps"] = completed;
  summary["simulated_time_s"] = state.time;
  summary["rk4_substeps"] = substeps;
  summary["wall_time_s"] = wall;
  summary["final_state"] = {{"position_m", {state.x(0), state.x(1)}},
                            {"theta_deg", state.x(2) / kDegree},
                            {"velocity_m_s", {state.x(3), state.x(4)}},
                            {"omega_deg_s", state.x(5) / kDegree}};
  summary["slope_acceleration_lab_m_s2"] = {state.slope_acceleration_lab.x(),
                                            state.slope_acceleration_lab.y()};
  summary["thruster_impulse_N_s"] = impulse_total;
  summary["saturated_steps"] = saturated_steps;
  summary["stable_at_end"] = dynamics::IsPlanarStable(model, state.x);
  summary["stable_steps"] = stable_steps;
  summary["left_floor"] = left_floor;
  summary["seed"] = seed;
  SimulationOutput output;
  output.history_csv = std::move(csv);
  output.summary = std::move(summary);
  output.resolved_config_yaml = "vehicle: planar\n" + dynamics::PlanarPlatformSpecToYaml(spec) +
                                fmt::format("simulation:\n  duration: {}\n  seed: {}\n  actuation: {}\n",
                                            duration, seed, dynamics::ToString(spec.actuation));

  output.report += fmt::format("simulate: planar platform, {} steps of {:g} s ({:g} s simulated), seed {}\n",
                               completed, spec.control_step, state.time, seed);
  output.report += fmt::format("  final pose [{:.4f} m, {:.4f} m, {:.2f} deg], speed {:.4f} m/s, stable {}\n",
                               state.x(0), state.x(1), state.x(2) / kDegree, state.x.segment<2>(3).norm(),
                               output.summary["stable_at_end"].get<bool>() ? "yes" : "no");
  output.report += fmt::format("  thruster impulse {:.3f} N s, {} saturated steps\n", impulse_total, saturated_steps);
  if (out.non_finite) {
    output.failure = "the planar state became non-finite at t = " + FormatNumber(state.time) +
                     " s; check the config's magnitudes";
  }
  return output;
}

}  // namespace sloshdock::eval
