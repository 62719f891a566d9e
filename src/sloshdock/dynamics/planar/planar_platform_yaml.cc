#include "sloshdock/dynamics/planar/planar_platform_yaml.h"

#include "sloshdock/dynamics/planar/planar_platform_fields.h"

namespace sloshdock::dynamics {

std::string PlanarPlatformSpecToYaml(const PlanarPlatformSpec& spec) {
  return SpecFieldsToYaml(spec, kPlanarPlatformFields);
}

}  // namespace sloshdock::dynamics
