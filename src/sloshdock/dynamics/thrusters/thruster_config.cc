#include "sloshdock/dynamics/thrusters/thruster_config.h"

#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/thrusters/thruster_spec_fields.h"

namespace sloshdock::dynamics {

void ReadThrusterSpec(const ConfigNode& node, ThrusterSpec* spec) {
  SpecReader reader(node);
  VisitThrusterFields(reader, *spec);
  ValidateThrusterSpec(*spec, node.path());
}

}  // namespace sloshdock::dynamics
