// The open-loop run of `sloshdock simulate` (and of the Python module's sloshdock.simulate): the
// tanker or the planar platform from a YAML config (vehicle, initial state, command schedule),
// producing the time history, a summary and the resolved config.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sloshdock/common/config_node.h"

namespace sloshdock::eval {

struct SimulationOutput {
  std::string history_csv;           // history.csv: a header, then one row per control step
  nlohmann::json summary;            // summary.json
  std::string resolved_config_yaml;  // resolved_config.yaml
  std::string report;                // the lines `simulate` prints (each ends with a newline)
  // "" after a complete run; else the message of the run's end on a non-finite state (the
  // history holds the steps up to it).
  std::string failure;
};

// Runs the config `root` read from `config_path` (vehicle: tanker, the default, or planar).
// Throws InputError on bad input (unknown keys, values out of range) before anything runs.
SimulationOutput RunSimulation(const std::string& config_path, const ConfigNode& root);

// The tanker and planar branches of RunSimulation.
SimulationOutput RunTankerSimulation(const std::string& config_path, const ConfigNode& root);
SimulationOutput RunPlanarSimulation(const std::string& config_path, const ConfigNode& root);

// Everything RunSimulation reads and checks before its first step (the inputs, unknown keys and
// the model built from them), without running: throws the same InputErrors. For checks of a
// config alone (fuzz/fuzz_command_config.cc).
void CheckSimulationConfig(const std::string& config_path, const ConfigNode& root);
void CheckTankerSimulationConfig(const std::string& config_path, const ConfigNode& root);
void CheckPlanarSimulationConfig(const std::string& config_path, const ConfigNode& root);

}  // namespace sloshdock::eval
