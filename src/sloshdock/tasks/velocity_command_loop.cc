#include "sloshdock/tasks/velocity_command_loop.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/orbit/orbit.h"
#include "sloshdock/tasks/velocity_command_fields.h"

namespace sloshdock::tasks {

void ValidateVelocityCommandSpec(const VelocityCommandSpec& spec) {
  ValidateSpecFields(spec, [](auto& f, VelocityCommandSpec& s) { VisitVelocityCommandFields(f, s); }, "task");
}

Eigen::Vector3d CommandedVelocity(const VelocityCommandSpec& s, const Eigen::Vector3d& action) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const double a = std::clamp(action[i], -1.0, 1.0);
    const double magnitude = s.exponent == 1.0 ? std::abs(a) : portable::Pow(std::abs(a), s.exponent);
    v[i] = s.speed_limit * (a < 0.0 ? -magnitude : magnitude);
  }
  return v;
}

Eigen::Vector3d GovernedVelocity(const VelocityCommandSpec& s, const dynamics::DockingScenarioSpec& scenario,
                                 const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd) {
  if (s.governor_margin == 0.0) return v_cmd;
  const double cap =
      s.governor_margin * (scenario.speed_limit_base + scenario.speed_limit_slope * (r_rsw - scenario.target_port).norm()) +
      s.governor_ramp * std::max(0.0, r_rsw.norm() - scenario.keep_out_radius);
  const double speed = v_cmd.norm();
  return speed > cap ? Eigen::Vector3d(v_cmd * (cap / speed)) : v_cmd;
}

Eigen::Vector3d GatedVelocity(const VelocityCommandSpec& s, const dynamics::DockingScenarioSpec& scenario,
                              const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd) {
  const double distance = r_rsw.norm();
  if (s.gate_cone == 0.0 || distance >= scenario.keep_out_radius + s.gate_margin || distance == 0.0) return v_cmd;
  const Eigen::Vector3d from_docked = r_rsw - dynamics::DockedPosition(scenario);
  const Eigen::Vector3d lateral(from_docked.x(), 0.0, from_docked.z());  // offset from the -S axis
  const double to_go = -from_docked.y();
  const double gate_radius =
      s.gate_floor + s.gate_cone * std::max(0.0, to_go) * portable::Tan(scenario.corridor_half_angle_deg * M_PI / 180.0);
  const double offset = lateral.norm();
  if (offset <= gate_radius) return v_cmd;  // so from here on offset > 0
  // The nearest velocity to v_cmd that neither closes (v . inward <= 0) nor, inside the sphere,
  // widens (v . outward <= 0): the projection onto the cone of the two half-spaces.
  const Eigen::Vector3d inward = -r_rsw / distance;
  const double closing = v_cmd.dot(inward);
  if (distance >= scenario.keep_out_radius) {
    return closing > 0.0 ? Eigen::Vector3d(v_cmd - closing * inward) : v_cmd;
  }
  const Eigen::Vector3d outward = lateral / offset;
  const double widening = v_cmd.dot(outward);
  if (closing <= 0.0 && widening <= 0.0) return v_cmd;
  const Eigen::Vector3d on_first = v_cmd - std::max(0.0, closing) * inward;
  if (closing > 0.0 && on_first.dot(outward) <= 0.0) return on_first;
  const Eigen::Vector3d on_second = v_cmd - std::max(0.0, widening) * outward;
  if (widening > 0.0 && on_second.dot(inward) <= 0.0) return on_second;
  const Eigen::Vector3d edge = inward.cross(outward);  // both planes hold it
  const double edge_norm = edge.norm();
  if (edge_norm == 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d d = edge / edge_norm;
  return v_cmd.dot(d) * d;
}

Eigen::Vector3d ZoneKeptVelocity(const VelocityCommandSpec& s, const dynamics::DockingScenarioSpec& scenario,
                                 const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd) {
  if (s.zone_ramp == 0.0) return v_cmd;
  Eigen::Vector3d v = v_cmd;
  for (int i = 0; i < 3; ++i) {
    const double up = s.zone_ramp * std::max(0.0, scenario.zone_max[i] - r_rsw[i] - s.zone_margin);
    const double down = s.zone_ramp * std::max(0.0, r_rsw[i] - scenario.zone_min[i] - s.zone_margin);
    v[i] = std::clamp(v[i], -down, up);
  }
  return v;
}

Eigen::Vector3d ShieldedVelocity(const VelocityCommandSpec& s, const dynamics::DockingScenarioSpec& scenario,
                                 const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd) {
  return GovernedVelocity(s, scenario, r_rsw, ZoneKeptVelocity(s, scenario, r_rsw, GatedVelocity(s, scenario, r_rsw, v_cmd)));
}

VelocityCommandLoop::VelocityCommandLoop(const VelocityCommandSpec& spec,
                                         const mpc::AttitudeTrackerSpec& attitude,
                                         const dynamics::TankerModel& model)
    : spec_(spec), attitude_(attitude, model), nominal_orbit_(model.orbit), mass_(model.total_mass) {
  ValidateVelocityCommandSpec(spec_);
  nominal_orbit_.kind = dynamics::OrbitModelKind::kClohessyWiltshire;
  force_limit_ = model.thrusters.wrench_limit.head<3>();
}

dynamics::TankerWrench VelocityCommandLoop::Wrench(const dynamics::TankerState& state,
                                                   const Eigen::Vector3d& v_cmd) const {
  const Eigen::Vector3d acceleration =
      spec_.gain * (v_cmd - state.v_rsw) -
      dynamics::RelativeGravityAcceleration(nominal_orbit_, state.r_rsw, state.v_rsw);
  Eigen::Vector3d force_body = state.q_rsw_body.conjugate() * (mass_ * acceleration);
  double scale = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(force_body[i]) > force_limit_[i]) scale = std::min(scale, force_limit_[i] / std::abs(force_body[i]));
  }
  force_body *= scale;
  dynamics::TankerWrench wrench;
  wrench.head<3>() = force_body;
  wrench.tail<3>() = attitude_.Torque(state, dynamics::DockingAttitude(), force_body);
  return wrench;
}

}  // namespace sloshdock::tasks
