// Writing the resolved PlanarPlatformSpec as YAML for a run folder (docs/design.md rule 8); the keys
// are those ReadPlanarPlatformSpec reads, so the output can be fed back as a config.
#pragma once

#include <string>

#include "sloshdock/dynamics/planar/planar_platform.h"

namespace sloshdock::dynamics {

// The platform, thrusters and lab_effects sections, every field.
std::string PlanarPlatformSpecToYaml(const PlanarPlatformSpec& spec);

}  // namespace sloshdock::dynamics
