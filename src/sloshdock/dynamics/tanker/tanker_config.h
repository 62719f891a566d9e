// Reading a TankerSpec and an initial TankerState from YAML (configs/docking_fill*.yaml).
//
// Sections: orbit, tanker, tank (with slosh_table: FILE, an equivalent-pendulum table in the
// format of SpherePendulumTable::Parse), thrusters, simulation (control_step, max_substep,
// actuation), initial_state. Keys absent from the file keep the struct defaults; every value is
// validated and an unknown key is reported by the caller's ConfigNode::RequireAllKeysUsed().
#pragma once

#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"

namespace sloshdock::dynamics {

// Reads the sections present in `root`. Throws InputError naming the field on bad input; the
// model is not built here (BuildTankerModel validates the combination). A relative
// tank.slosh_table is resolved against `config_folder`, the folder of the YAML file ("" = the
// current directory, for text that did not come from a file), and stored as an absolute path.
void ReadTankerSpec(const ConfigNode& root, TankerSpec* spec,
                    const std::string& config_folder = "");

// Reads `initial_state`: position [m, RSW], velocity [m/s, RSW], attitude_quaternion
// [qx, qy, qz, q4] (body -> RSW) or attitude_axis_angle_deg [ax, ay, az, angle],
// body_rate_deg [deg/s, body, inertial], pendulum_direction [unit, body],
// pendulum_relative_rate_deg [deg/s, body, relative to the tank].
void ReadTankerInitialState(const ConfigNode& root, TankerState* state);

// Writes the resolved spec as YAML (every field), for the run folder (docs/design.md rule 8);
// tank.slosh_table only when a table file is set.
std::string TankerSpecToYaml(const TankerSpec& spec);

}  // namespace sloshdock::dynamics
