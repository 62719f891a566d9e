// The fields of a SloshSpec (the `tank` section), listed once for reading, validation and YAML
// writing (common/spec_fields.h). The list has no section of its own: the caller visits it
// inside `tank`, or validates it with SpecValidator(prefix).
//
// Not in the list: the derived scales (slosh_mass_scale, length_scale, damping_scale) and the
// loaded table, which are no config keys.
#pragma once

#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/slosh/slosh_params.h"

namespace sloshdock::dynamics {

// In the order of configs/docking_fill*.yaml. The auto numbers are range-checked only when set
// (>= 0), after the walk (BuildSloshParams).
template <class Fields>
void VisitSloshFields(Fields& f, SloshSpec& s) {
  f.Number("radius", &s.radius, Allowed::In(1e-3, 100.0));
  f.Number("fill", &s.fill, Allowed::InOpen(0.0, 1.0));
  f.Number("liquid_density", &s.liquid_density, Allowed::Positive());
  f.Number("liquid_viscosity", &s.liquid_viscosity, Allowed::Positive());
  f.Number("surface_tension", &s.surface_tension, Allowed::Positive());
  f.Choice("slosh_model", &s.model,
           {{"coupled", SloshModelKind::kCoupled}, {"rigid", SloshModelKind::kRigid}, {"frozen", SloshModelKind::kFrozen}});
  // A file (stored absolute) or a builtin: keyword; "" keeps the built-in table.
  f.Path("slosh_table", &s.table_path, EmptyPath::kOmitted);
  f.NumberOrAuto("damping_ratio", &s.damping_ratio, AutoWrite::kWritten);
  f.NumberOrAuto("damping_reference_acceleration", &s.damping_reference_acceleration, AutoWrite::kWritten);
  // These two are left out while auto and written with 17 digits when set.
  f.NumberOrAuto("damping_exponent", &s.damping_exponent, AutoWrite::kOmitted, NumberStyle::kDigits17);
  f.NumberOrAuto("quadratic_damping", &s.quadratic_damping, AutoWrite::kOmitted, NumberStyle::kDigits17);
  // Its norm is checked after the walk.
  f.Vector("frozen_direction", &s.frozen_direction);
}

}  // namespace sloshdock::dynamics
