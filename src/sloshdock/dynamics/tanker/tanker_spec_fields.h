// The fields of a TankerSpec (sections orbit, tanker, tank, thrusters, simulation), listed once
// for reading, validation and YAML writing (common/spec_fields.h).
#pragma once

#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/orbit/orbit_spec_fields.h"
#include "sloshdock/dynamics/slosh/slosh_spec_fields.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/thrusters/thruster_spec_fields.h"

namespace sloshdock::dynamics {

// The `tanker` section. The triangle inequality of the principal moments and the tank offset's
// norm are checked after the walk (ValidateBody).
template <class Fields>
void VisitTankerBodyFields(Fields& f, TankerBodySpec& s) {
  f.Number("dry_mass", &s.dry_mass, Allowed::Positive());
  f.Vector("dry_inertia", &s.dry_inertia, Allowed::Positive());
  f.Vector("tank_offset", &s.tank_offset);
  f.Vector("docking_port", &s.docking_port);
}

// The integrator's fields of the `simulation` section; the longest substep is bounded by the
// control step, checked before it.
template <class Fields>
void VisitIntegratorFields(Fields& f, IntegratorSpec& s) {
  f.Number("control_step", &s.control_step, Allowed::In(1e-4, 100.0));
  f.Number("max_substep", &s.max_substep, Allowed::In(1e-6, s.control_step));
}

// The whole spec, in the order of configs/docking_fill*.yaml.
template <class Fields>
void VisitTankerFields(Fields& f, TankerSpec& s) {
  f.Section("orbit", [&] { VisitOrbitFields(f, s.orbit); });
  f.Section("tanker", [&] { VisitTankerBodyFields(f, s.body); });
  f.Section("tank", [&] { VisitSloshFields(f, s.slosh); });
  f.Section("thrusters", [&] { VisitThrusterFields(f, s.thrusters); });
  f.Section("simulation", [&] {
    VisitIntegratorFields(f, s.integrator);
    f.Choice("actuation", &s.actuation, {{"thrusters", ActuationKind::kThrusters}, {"ideal", ActuationKind::kIdeal}});
  });
}

}  // namespace sloshdock::dynamics
