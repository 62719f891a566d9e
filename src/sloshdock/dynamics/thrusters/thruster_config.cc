#include "sloshdock/dynamics/thrusters/thruster_config.h"

#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/thrusters/thruster_spec_fields.h"

namespace sloshdock::dynamics {

void ReadThrusterSpec(const ConfigNode& node, ThrusterSpec* spec) {
  ReadSpecFields(node, spec, [](auto& f, ThrusterSpec& s) { VisitThrusterFields(f, s); });
  ValidateThrusterSpec(*spec, node.path());
}

}  // namespace sloshdock::dynamics
