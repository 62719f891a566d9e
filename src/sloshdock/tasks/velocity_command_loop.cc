#include "sloshdock/tasks/velocity_command_loop.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/orbit/orbit.h"

namespace sloshdock::tasks {

void ValidateVelocityCommandSpec(const VelocityCommandSpec& s) {
  RequireInRange("task.velocity_speed_limit", s.speed_limit, 1e-4, 10.0);
  RequireInRange("task.velocity_exponent", s.exponent, 1.0, 5.0);
  RequireInRange("task.velocity_gain", s.gain, 1e-4, 10.0);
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
