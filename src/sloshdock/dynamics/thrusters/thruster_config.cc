#include "sloshdock/dynamics/thrusters/thruster_config.h"

namespace sloshdock::dynamics {

void ReadThrusterSpec(const ConfigNode& node, ThrusterSpec* spec) {
  node.Read("max_thrust", &spec->max_thrust);
  node.Read("arm", &spec->arm);
  node.Read("min_on_time", &spec->min_on_time);
  std::string policy = ToString(spec->min_impulse_policy);
  node.ReadChoice("min_impulse_policy", {"round", "exact"}, &policy);
  spec->min_impulse_policy = ParseMinImpulsePolicy(node.PathOf("min_impulse_policy"), policy);
  ValidateThrusterSpec(*spec, node.path());
}

}  // namespace sloshdock::dynamics
