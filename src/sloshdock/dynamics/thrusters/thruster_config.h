// Reading ThrusterSpec from a YAML map (keys: max_thrust, arm, min_on_time, min_impulse_policy).
#pragma once

#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/thrusters/thruster_layout.h"

namespace sloshdock::dynamics {

// Overwrites the fields present in `node` and validates the result (InputError on bad input).
void ReadThrusterSpec(const ConfigNode& node, ThrusterSpec* spec);

}  // namespace sloshdock::dynamics
