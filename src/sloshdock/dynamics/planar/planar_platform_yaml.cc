#include "sloshdock/dynamics/planar/planar_platform_yaml.h"

#include <sstream>

namespace sloshdock::dynamics {

std::string PlanarPlatformSpecToYaml(const PlanarPlatformSpec& spec) {
  std::ostringstream out;
  out.precision(17);
  auto flag = [](bool b) { return b ? "true" : "false"; };
  const PlanarLabEffectsSpec& lab = spec.lab_effects;
  out << "platform:\n"
      << "  mass: " << spec.mass << "\n"
      << "  inertia: " << spec.inertia << "\n"
      << "  floor_length_x: " << spec.floor_length_x << "\n"
      << "  floor_length_y: " << spec.floor_length_y << "\n"
      << "  control_step: " << spec.control_step << "\n"
      << "  max_substep: " << spec.max_substep << "\n"
      << "  position_tolerance: " << spec.stability.position_tolerance << "\n"
      << "  speed_tolerance: " << spec.stability.speed_tolerance << "\n"
      << "  angle_tolerance_deg: " << spec.stability.angle_tolerance_deg << "\n"
      << "  rate_tolerance_deg: " << spec.stability.rate_tolerance_deg << "\n"
      << "thrusters:\n"
      << "  max_thrust: " << spec.thrusters.max_thrust << "\n"
      << "  arm: " << spec.thrusters.arm << "\n"
      << "  min_on_time: " << spec.thrusters.min_on_time << "\n"
      << "  min_impulse_policy: " << ToString(spec.thrusters.min_impulse_policy) << "\n"
      << "lab_effects:\n"
      << "  measurement_noise: " << flag(lab.measurement_noise) << "\n"
      << "  position_noise_std: " << lab.position_noise_std << "\n"
      << "  angle_noise_std_deg: " << lab.angle_noise_std_deg << "\n"
      << "  measurement_rate: " << lab.measurement_rate << "\n"
      << "  actuation_delay: " << flag(lab.actuation_delay) << "\n"
      << "  delay: " << lab.delay << "\n"
      << "  floor_slope: " << flag(lab.floor_slope) << "\n"
      << "  slope_mode: " << ToString(lab.slope_mode) << "\n"
      << "  slope_acceleration: " << lab.slope_acceleration << "\n"
      << "  slope_direction_deg: " << lab.slope_direction_deg << "\n";
  return out.str();
}

}  // namespace sloshdock::dynamics
