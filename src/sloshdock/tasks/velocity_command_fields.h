// The fields of the velocity-command inner loop (velocity_command_loop.h), in the `task` section
// as the keys velocity_<field>: docking_task_spec.cc reads and writes them there,
// velocity_command_loop.cc validates them on their own.
#pragma once

#include "sloshdock/common/spec_fields.h"
#include "sloshdock/tasks/velocity_command_loop.h"

namespace sloshdock::tasks {

template <class Fields>
void VisitVelocityCommandFields(Fields& f, VelocityCommandSpec& s) {
  f.Number("velocity_speed_limit", &s.speed_limit, Allowed::In(1e-4, 10.0));
  f.Number("velocity_exponent", &s.exponent, Allowed::In(1.0, 5.0));
  f.Number("velocity_gain", &s.gain, Allowed::In(1e-4, 10.0));
  f.Number("velocity_governor_margin", &s.governor_margin, Allowed::In(0.0, 1.0));
  f.Number("velocity_governor_ramp", &s.governor_ramp, Allowed::In(0.0, 10.0));
  f.Number("velocity_gate_cone", &s.gate_cone, Allowed::In(0.0, 1.0));
  f.Number("velocity_gate_margin", &s.gate_margin, Allowed::In(0.0, 100.0));
  f.Number("velocity_gate_floor", &s.gate_floor, Allowed::In(0.0, 1.0));
  f.Number("velocity_zone_ramp", &s.zone_ramp, Allowed::In(0.0, 10.0));
  f.Number("velocity_zone_margin", &s.zone_margin, Allowed::In(0.0, 50.0));
}

}  // namespace sloshdock::tasks
