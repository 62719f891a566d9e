// The planar-platform branch of `sloshdock simulate` (vehicle: planar).
#pragma once

#include <string>

#include "sloshdock/common/config_node.h"

namespace sloshdock::cli {

// Runs the planar config `root` and writes history.csv, summary.json, resolved_config.yaml
// into `out_dir`. Throws InputError on bad input.
void RunPlanarSimulation(const std::string& config_path, const std::string& out_dir,
                         const ConfigNode& root);

}  // namespace sloshdock::cli
