#include "sloshdock/mpc/mpc_spec.h"

#include <cmath>
#include <sstream>

#include "sloshdock/common/error.h"

namespace sloshdock::mpc {

const char* ToString(HorizonMode mode) {
  switch (mode) {
    case HorizonMode::kReceding: return "receding";
    case HorizonMode::kShrinking: return "shrinking";
    case HorizonMode::kArrival: return "arrival";
  }
  return "receding";
}

const char* ToString(InputCost cost) {
  return cost == InputCost::kQuadratic ? "quadratic" : "l1";
}

const char* ToString(QpBackend backend) {
  return backend == QpBackend::kRiccatiIpm ? "riccati" : "ipopt";
}

void ValidateHorizonTiming(int horizon, double stage_dt, double replan_period,
                           double min_stage_dt, double max_stage_dt, bool replan_within_stage) {
  RequireInRange("mpc.horizon", horizon, 2, 1000);
  RequireInRange("mpc.stage_dt", stage_dt, min_stage_dt, max_stage_dt);
  auto whole = [](double ratio) { return std::fabs(ratio - std::round(ratio)) <= 1e-9; };
  if (replan_within_stage && replan_period < stage_dt) {
    // Re-planning inside a stage: the stage must hold a whole number of re-plan periods.
    RequireInRange("mpc.replan_period", replan_period, 0.01, stage_dt);
    if (!whole(stage_dt / replan_period)) {
      ThrowOutOfRange("mpc.replan_period", replan_period,
                      "a whole multiple or a whole fraction of mpc.stage_dt = " + FormatNumber(stage_dt));
    }
    return;
  }
  RequireInRange("mpc.replan_period", replan_period, stage_dt, stage_dt * horizon);
  if (!whole(replan_period / stage_dt)) {
    ThrowOutOfRange("mpc.replan_period", replan_period,
                    std::string("a whole multiple ") + (replan_within_stage ? "or a whole fraction " : "") +
                        "of mpc.stage_dt = " + FormatNumber(stage_dt));
  }
}

void ValidateMpcSpec(const MpcSpec& s) {
  ValidateHorizonTiming(s.horizon, s.stage_dt, s.replan_period, 0.01, 100.0, true);
  RequirePositive("mpc.docking_time", s.docking_time);
  RequirePositive("mpc.max_force", s.max_force);
  RequirePositive("mpc.position_weight", s.position_weight);
  RequireNonNegative("mpc.velocity_weight", s.velocity_weight);
  RequirePositive("mpc.force_weight", s.force_weight);
  RequireInRange("mpc.l1_force_weight", s.l1_force_weight, 1e-6, 1e6);
  RequireInRange("mpc.l1_force_quadratic_weight", s.l1_force_quadratic_weight, 1e-12, 1e3);
  RequireInRange("mpc.transfer_distance", s.transfer_distance, 0.0, 1000.0);
  RequireInRange("mpc.transfer_speed", s.transfer_speed, 1e-3, 1.0);
  RequireInRange("mpc.transfer_horizon", s.transfer_horizon, 2, 1000);
  RequireInRange("mpc.transfer_stage_dt", s.transfer_stage_dt, 0.1, 1000.0);
  // The transfer's timing, checked as the planner's own but named as the transfer's.
  try {
    ValidateHorizonTiming(s.transfer_horizon, s.transfer_stage_dt, s.transfer_replan_period, 0.1,
                          1000.0, true);
  } catch (const InputError&) {
    ThrowOutOfRange("mpc.transfer_replan_period", s.transfer_replan_period,
                    "a whole multiple or a whole fraction of mpc.transfer_stage_dt = " +
                        FormatNumber(s.transfer_stage_dt) + " within the transfer horizon");
  }
  RequireInRange("mpc.transfer_max_speed", s.transfer_max_speed, 1e-3, 1.0);
  RequireInRange("mpc.transfer_tube_position", s.transfer_tube_position, 1e-3, 100.0);
  RequireInRange("mpc.transfer_tube_speed", s.transfer_tube_speed, 1e-5, 1.0);
  RequireInRange("mpc.gate_speed", s.gate_speed, 0.0, 0.2);
  RequireInRange("mpc.gate_position_weight", s.gate_position_weight, 1e-6, 1e6);
  RequireInRange("mpc.gate_velocity_weight", s.gate_velocity_weight, 1e-6, 1e8);
  RequireInRange("mpc.terminal_weight_factor", s.terminal_weight_factor, 1e-3, 1e6);
  RequirePositive("mpc.max_speed", s.max_speed);
  RequirePositive("mpc.slack_l1", s.slack_l1);
  RequireNonNegative("mpc.slack_l2", s.slack_l2);
  RequireNonNegative("mpc.activation_margin", s.activation_margin);
  RequireInRange("mpc.constraint_margin", s.constraint_margin, 0.0, 10.0);
  RequireInRange("mpc.speed_margin", s.speed_margin, 0.0, 0.9);
  RequireInRange("mpc.speed_box_axial_share", s.speed_box_axial_share, 0.0, 0.99);
  RequireInRange("mpc.contact_speed", s.contact_speed, 0.0, 0.05);
  RequireInRange("mpc.contact_overshoot", s.contact_overshoot, 0.0, 5.0);
  RequireInRange("mpc.initial_rounds", s.initial_rounds, 1, 20);
  RequireInRange("mpc.solver_tolerance", s.solver_tolerance, 1e-14, 1e-3);
  RequireInRange("mpc.max_iterations", s.max_iterations, 1, 10000);
}

void ValidateAttitudeTrackerSpec(const AttitudeTrackerSpec& s) {
  RequireInRange("attitude.bandwidth", s.bandwidth, 1e-4, 10.0);
  RequireInRange("attitude.damping", s.damping, 0.1, 5.0);
  RequireInOpenRange("attitude.max_torque_fraction", s.max_torque_fraction, 0.0, 1.0);
}

void ReadMpcSpec(const ConfigNode& root, MpcSpec* s) {
  if (root.Has("mpc")) {
    const ConfigNode n = root.Child("mpc");
    n.Read("horizon", &s->horizon);
    n.Read("stage_dt", &s->stage_dt);
    n.Read("replan_period", &s->replan_period);
    std::string mode = ToString(s->mode);
    n.ReadChoice("mode", {"receding", "shrinking"}, &mode);
    s->mode = mode == "receding" ? HorizonMode::kReceding : HorizonMode::kShrinking;
    n.Read("docking_time", &s->docking_time);
    n.Read("max_force", &s->max_force);
    n.Read("position_weight", &s->position_weight);
    n.Read("velocity_weight", &s->velocity_weight);
    n.Read("force_weight", &s->force_weight);
    std::string input_cost = ToString(s->input_cost);
    n.ReadChoice("input_cost", {"quadratic", "l1"}, &input_cost);
    s->input_cost = input_cost == "quadratic" ? InputCost::kQuadratic : InputCost::kL1;
    std::string approach_cost = ToString(s->approach_input_cost);
    n.ReadChoice("approach_input_cost", {"quadratic", "l1"}, &approach_cost);
    s->approach_input_cost = approach_cost == "quadratic" ? InputCost::kQuadratic : InputCost::kL1;
    n.Read("l1_force_weight", &s->l1_force_weight);
    n.Read("l1_force_quadratic_weight", &s->l1_force_quadratic_weight);
    n.Read("transfer_distance", &s->transfer_distance);
    n.Read("transfer_speed", &s->transfer_speed);
    n.Read("transfer_stage_dt", &s->transfer_stage_dt);
    n.Read("transfer_horizon", &s->transfer_horizon);
    n.Read("transfer_replan_period", &s->transfer_replan_period);
    n.Read("transfer_max_speed", &s->transfer_max_speed);
    n.Read("transfer_tube_position", &s->transfer_tube_position);
    n.Read("transfer_tube_speed", &s->transfer_tube_speed);
    n.Read("gate_speed", &s->gate_speed);
    n.Read("gate_position_weight", &s->gate_position_weight);
    n.Read("gate_velocity_weight", &s->gate_velocity_weight);
    n.Read("terminal_weight_factor", &s->terminal_weight_factor);
    n.Read("max_speed", &s->max_speed);
    n.Read("slack_l1", &s->slack_l1);
    n.Read("slack_l2", &s->slack_l2);
    n.Read("activation_margin", &s->activation_margin);
    n.Read("constraint_margin", &s->constraint_margin);
    n.Read("speed_margin", &s->speed_margin);
    n.Read("speed_box_axial_share", &s->speed_box_axial_share);
    n.Read("contact_speed", &s->contact_speed);
    n.Read("contact_overshoot", &s->contact_overshoot);
    n.Read("initial_rounds", &s->initial_rounds);
    std::string backend = ToString(s->backend);
    n.ReadChoice("solver", {"riccati", "ipopt"}, &backend);
    s->backend = backend == "riccati" ? QpBackend::kRiccatiIpm : QpBackend::kIpopt;
    n.Read("solver_tolerance", &s->solver_tolerance);
    n.Read("max_iterations", &s->max_iterations);
  }
  ValidateMpcSpec(*s);
}

void PinPreFuelGuidanceDefaults(MpcSpec* spec) {
  spec->input_cost = InputCost::kQuadratic;
  spec->speed_box_axial_share = 0.0;
}

void ReadAttitudeTrackerSpec(const ConfigNode& root, AttitudeTrackerSpec* s) {
  if (root.Has("attitude")) {
    const ConfigNode n = root.Child("attitude");
    n.Read("bandwidth", &s->bandwidth);
    n.Read("damping", &s->damping);
    n.Read("max_torque_fraction", &s->max_torque_fraction);
  }
  ValidateAttitudeTrackerSpec(*s);
}

std::string MpcSpecToYaml(const MpcSpec& s, const AttitudeTrackerSpec& a) {
  std::ostringstream out;
  out.precision(17);
  out << "mpc:\n"
      << "  horizon: " << s.horizon << "\n"
      << "  stage_dt: " << s.stage_dt << "\n"
      << "  replan_period: " << s.replan_period << "\n"
      << "  mode: " << ToString(s.mode) << "\n"
      << "  docking_time: " << s.docking_time << "\n"
      << "  max_force: " << s.max_force << "\n"
      << "  position_weight: " << s.position_weight << "\n"
      << "  velocity_weight: " << s.velocity_weight << "\n"
      << "  force_weight: " << s.force_weight << "\n"
      << "  input_cost: " << ToString(s.input_cost) << "\n"
      << "  approach_input_cost: " << ToString(s.approach_input_cost) << "\n"
      << "  l1_force_weight: " << s.l1_force_weight << "\n"
      << "  l1_force_quadratic_weight: " << s.l1_force_quadratic_weight << "\n"
      << "  transfer_distance: " << s.transfer_distance << "\n"
      << "  transfer_speed: " << s.transfer_speed << "\n"
      << "  transfer_stage_dt: " << s.transfer_stage_dt << "\n"
      << "  transfer_horizon: " << s.transfer_horizon << "\n"
      << "  transfer_replan_period: " << s.transfer_replan_period << "\n"
      << "  transfer_max_speed: " << s.transfer_max_speed << "\n"
      << "  transfer_tube_position: " << s.transfer_tube_position << "\n"
      << "  transfer_tube_speed: " << s.transfer_tube_speed << "\n"
      << "  gate_speed: " << s.gate_speed << "\n"
      << "  gate_position_weight: " << s.gate_position_weight << "\n"
      << "  gate_velocity_weight: " << s.gate_velocity_weight << "\n"
      << "  terminal_weight_factor: " << s.terminal_weight_factor << "\n"
      << "  max_speed: " << s.max_speed << "\n"
      << "  slack_l1: " << s.slack_l1 << "\n"
      << "  slack_l2: " << s.slack_l2 << "\n"
      << "  activation_margin: " << s.activation_margin << "\n"
      << "  constraint_margin: " << s.constraint_margin << "\n"
      << "  speed_margin: " << s.speed_margin << "\n"
      << "  speed_box_axial_share: " << s.speed_box_axial_share << "\n"
      << "  contact_speed: " << s.contact_speed << "\n"
      << "  contact_overshoot: " << s.contact_overshoot << "\n"
      << "  initial_rounds: " << s.initial_rounds << "\n"
      << "  solver: " << ToString(s.backend) << "\n"
      << "  solver_tolerance: " << s.solver_tolerance << "\n"
      << "  max_iterations: " << s.max_iterations << "\n"
      << "attitude:\n"
      << "  bandwidth: " << a.bandwidth << "\n"
      << "  damping: " << a.damping << "\n"
      << "  max_torque_fraction: " << a.max_torque_fraction << "\n";
  return out.str();
}

}  // namespace sloshdock::mpc
