// Settings of the MPC-only controller's attitude tracker (docs/physics.md section 7): the
// closed-loop response of its attitude loop and its torque limit. Mirrored by the `attitude`
// section of configs/mpc.yaml.
#pragma once

#include <string>

#include "sloshdock/common/config_node.h"

namespace sloshdock::mpc {

struct AttitudeTrackerSpec {
  double bandwidth = 0.3;              // closed-loop natural frequency of the attitude loop [rad/s]
  double damping = 0.9;                // closed-loop damping ratio [-]
  double max_torque_fraction = 0.5;    // torque per axis limited to this share of the thrusters' limit
};

// Reads the `attitude` section of `root` (when present) and validates (InputError).
void ReadAttitudeTrackerSpec(const ConfigNode& root, AttitudeTrackerSpec* spec);
void ValidateAttitudeTrackerSpec(const AttitudeTrackerSpec& spec);
// The `attitude` section, every field.
std::string AttitudeTrackerSpecToYaml(const AttitudeTrackerSpec& spec);

}  // namespace sloshdock::mpc
