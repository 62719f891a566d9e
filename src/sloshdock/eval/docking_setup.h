// The parts of a docking config shared by `plan` and `dock`: vehicle, scenario, MPC and
// attitude-tracker settings, read and validated from one YAML file.
#pragma once

#include <optional>
#include <string>

#include "sloshdock/common/config_node.h"
#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/tanker/tanker_faults.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"
#include "sloshdock/fdir/thruster_fdir_spec.h"
#include "sloshdock/mpc/docking/mpc_spec.h"

namespace sloshdock::eval {

struct DockingSetup {
  dynamics::TankerSpec tanker;
  dynamics::DockingScenarioSpec scenario;
  mpc::MpcSpec mpc;
  mpc::AttitudeTrackerSpec attitude;
  bool has_initial_state = false;
  dynamics::TankerState initial_state;  // from `initial_state` when present
  dynamics::FaultsSpec faults;          // of the truth (section `faults`, tanker_faults.h; off by default)
  fdir::ThrusterFdirSpec fdir;          // the vehicle's fault detection (section `fdir`; on by default)
};

// Reads `path` ("" = the built-in copy of configs/mpc_docking.yaml, data_paths.h); `fill`
// overrides tank.fill when given. A relative tank.slosh_table is taken from the file's folder.
// Unknown keys are rejected.
DockingSetup LoadDockingSetup(const std::string& path, std::optional<double> fill);

// The same from a parsed config; a relative tank.slosh_table is taken from `folder`.
DockingSetup ReadDockingSetup(const ConfigNode& root, const std::string& folder, std::optional<double> fill);

// The resolved config (every field) as YAML.
std::string DockingSetupToYaml(const DockingSetup& setup);

}  // namespace sloshdock::eval
