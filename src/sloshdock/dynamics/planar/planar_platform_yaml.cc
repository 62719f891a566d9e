#include "sloshdock/dynamics/planar/planar_platform_yaml.h"

#include "sloshdock/dynamics/planar/planar_platform_fields.h"

namespace sloshdock::dynamics {

std::string PlanarPlatformSpecToYaml(const PlanarPlatformSpec& spec) {
  PlanarPlatformSpec s = spec;
  SpecYamlWriter writer;
  VisitPlanarPlatformFields(writer, s);
  return writer.text();
}

}  // namespace sloshdock::dynamics
