// The fields of an OrbitSpec (the `orbit` section), listed once for reading, validation and
// YAML writing (common/spec_fields.h). The list has no section of its own: the caller visits it
// inside `orbit`, or validates it with SpecValidator(prefix).
#pragma once

#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/orbit/orbit.h"

namespace sloshdock::dynamics {

template <class Fields>
void VisitOrbitFields(Fields& f, OrbitSpec& s) {
  // Altitudes from 100 km to geostationary-and-beyond cover every use of a Hill frame here.
  f.Number("altitude", &s.altitude, Allowed::In(1e5, 1e8));
  f.Number("mu", &s.mu, Allowed::Positive());
  f.Number("earth_radius", &s.earth_radius, Allowed::Positive());
  f.Choice("model", &s.model,
           {{"cw", OrbitModelKind::kClohessyWiltshire}, {"two_body", OrbitModelKind::kTwoBody},
            {"inertial", OrbitModelKind::kInertial}});
}

}  // namespace sloshdock::dynamics
