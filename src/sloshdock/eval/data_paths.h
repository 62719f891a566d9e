// Where the CLI finds what it ships with, from any working directory: the default MPC-only
// docking config is built into the program (a copy of configs/mpc_docking.yaml taken at
// configure time), and the shipped models are looked up relative to the program.
#pragma once

#include <string>

namespace sloshdock::eval {

// The text of configs/mpc_docking.yaml as built into the program.
const char* BuiltInMpcDockingYaml();
// What a config option shows when it uses the built-in copy.
inline constexpr const char* kBuiltInMpcDockingName = "built-in configs/mpc_docking.yaml";

// The folder holding the shipped data (models/, configs/): $SLOSHDOCK_DATA_DIR when set, else
// the first of <program>/../.. (a build tree: build/apps/sloshdock), <program>/../share/sloshdock
// (an install) and the working directory that holds models/. Throws InputError naming the places
// looked at when none does.
std::string ShippedDataDirectory();

}  // namespace sloshdock::eval
