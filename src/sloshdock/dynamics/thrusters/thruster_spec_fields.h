// The fields of a ThrusterSpec, listed once for reading, validation and YAML writing
// (common/spec_fields.h). The list has no section of its own: the caller visits it inside its
// `thrusters` section, or validates it with SpecValidator("thrusters").
#pragma once

#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/thrusters/thruster_layout.h"

namespace sloshdock::dynamics {

// In the order of configs/docking_fill*.yaml. The minimum on-time is compared with the control
// step where that is known (BuildTankerModel, the planar platform).
template <class Fields>
void VisitThrusterFields(Fields& f, ThrusterSpec& s) {
  f.Number("max_thrust", &s.max_thrust, Allowed::Positive());
  f.Number("arm", &s.arm, Allowed::Positive());
  f.Number("min_on_time", &s.min_on_time, Allowed::NonNegative());
  f.Choice("min_impulse_policy", &s.min_impulse_policy,
           {{"round", MinImpulsePolicy::kRound}, {"exact", MinImpulsePolicy::kExact}});
}

}  // namespace sloshdock::dynamics
