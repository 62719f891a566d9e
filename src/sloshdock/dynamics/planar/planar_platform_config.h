// Reading the planar lab platform from a simulate config (configs/planar_platform.yaml).
//
// ReadPlanarPlatformSpec reads the sections `platform`, `thrusters` and `lab_effects`;
// ReadPlanarInitialState reads `initial_state`. Both overwrite only the keys present (an
// absent section keeps the defaults) and throw InputError naming the field, its value and the
// allowed range. `vehicle`, `simulation` and `commands` belong to the CLI, which also calls
// ConfigNode::RequireAllKeysUsed() once everything is read, so that a misspelt key is rejected.
// The writer of the same sections is PlanarPlatformSpecToYaml (planar_platform_yaml.h).
#pragma once

#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/planar/planar_platform.h"

namespace sloshdock::dynamics {

// Keys (units as in PlanarPlatformSpec):
//   platform: mass, inertia, floor_length_x, floor_length_y, control_step, max_substep,
//             position_tolerance, speed_tolerance, angle_tolerance_deg, rate_tolerance_deg
//   thrusters: max_thrust, arm, min_on_time, min_impulse_policy (round | exact)
//   lab_effects: measurement_noise, position_noise_std, angle_noise_std_deg, measurement_rate,
//                actuation_delay, delay, floor_slope, slope_mode (fixed | random),
//                slope_acceleration, slope_direction_deg
// `spec->actuation` is not read here (it is `simulation.actuation`, see ParsePlanarActuation).
// The whole spec is validated at the end (ValidatePlanarPlatformSpec).
void ReadPlanarPlatformSpec(const ConfigNode& root, PlanarPlatformSpec* spec);

// Reads `initial_state` {position: [x, y] [m], angle_deg [deg], velocity: [vx, vy] [m/s],
// rate_deg [deg/s]} (lab frame) into x0 = [x, y, theta, vx, vy, omega] [m, rad, m/s, rad/s],
// keeping the entries of *x0 whose key is absent. The position must lie on the floor of `spec`.
void ReadPlanarInitialState(const ConfigNode& root, const PlanarPlatformSpec& spec,
                            PlanarVector* x0);

}  // namespace sloshdock::dynamics
