#include "sloshdock/mpc/mpc_spec.h"

#include <cmath>
#include <sstream>

#include "sloshdock/common/error.h"

namespace sloshdock::mpc {

const char* ToString(HorizonMode mode) {
  return mode == HorizonMode::kReceding ? "receding" : "shrinking";
}

const char* ToString(QpBackend backend) {
  return backend == QpBackend::kRiccatiIpm ? "riccati" : "ipopt";
}

void ValidateHorizonTiming(int horizon, double stage_dt, double replan_period,
                           double min_stage_dt, double max_stage_dt) {
  RequireInRange("mpc.horizon", horizon, 2, 1000);
  RequireInRange("mpc.stage_dt", stage_dt, min_stage_dt, max_stage_dt);
  RequireInRange("mpc.replan_period", replan_period, stage_dt, stage_dt * horizon);
  const double ratio = replan_period / stage_dt;
  if (std::fabs(ratio - std::round(ratio)) > 1e-9) {
    ThrowOutOfRange("mpc.replan_period", replan_period,
                    "a whole multiple of mpc.stage_dt = " + FormatNumber(stage_dt));
  }
}

void ValidateMpcSpec(const MpcSpec& s) {
  ValidateHorizonTiming(s.horizon, s.stage_dt, s.replan_period, 0.01, 100.0);
  RequirePositive("mpc.docking_time", s.docking_time);
  RequirePositive("mpc.max_force", s.max_force);
  RequirePositive("mpc.position_weight", s.position_weight);
  RequireNonNegative("mpc.velocity_weight", s.velocity_weight);
  RequirePositive("mpc.force_weight", s.force_weight);
  RequireInRange("mpc.terminal_weight_factor", s.terminal_weight_factor, 1e-3, 1e6);
  RequirePositive("mpc.max_speed", s.max_speed);
  RequirePositive("mpc.slack_l1", s.slack_l1);
  RequireNonNegative("mpc.slack_l2", s.slack_l2);
  RequireNonNegative("mpc.activation_margin", s.activation_margin);
  RequireInRange("mpc.constraint_margin", s.constraint_margin, 0.0, 10.0);
  RequireInRange("mpc.speed_margin", s.speed_margin, 0.0, 0.9);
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
    n.Read("terminal_weight_factor", &s->terminal_weight_factor);
    n.Read("max_speed", &s->max_speed);
    n.Read("slack_l1", &s->slack_l1);
    n.Read("slack_l2", &s->slack_l2);
    n.Read("activation_margin", &s->activation_margin);
    n.Read("constraint_margin", &s->constraint_margin);
    n.Read("speed_margin", &s->speed_margin);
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
      << "  terminal_weight_factor: " << s.terminal_weight_factor << "\n"
      << "  max_speed: " << s.max_speed << "\n"
      << "  slack_l1: " << s.slack_l1 << "\n"
      << "  slack_l2: " << s.slack_l2 << "\n"
      << "  activation_margin: " << s.activation_margin << "\n"
      << "  constraint_margin: " << s.constraint_margin << "\n"
      << "  speed_margin: " << s.speed_margin << "\n"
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
