#include "sloshdock/mpc/attitude/attitude_tracker_spec.h"

#include "sloshdock/common/spec_fields.h"

namespace sloshdock::mpc {

namespace {

template <class Fields>
void VisitAttitudeTrackerFields(Fields& f, AttitudeTrackerSpec& s) {
  f.Section("attitude", [&] {
    f.Number("bandwidth", &s.bandwidth, Allowed::In(1e-4, 10.0));
    f.Number("damping", &s.damping, Allowed::In(0.1, 5.0));
    f.Number("max_torque_fraction", &s.max_torque_fraction, Allowed::InOpen(0.0, 1.0));
  });
}

}  // namespace

void ValidateAttitudeTrackerSpec(const AttitudeTrackerSpec& spec) {
  AttitudeTrackerSpec s = spec;
  SpecValidator validator;
  VisitAttitudeTrackerFields(validator, s);
}

void ReadAttitudeTrackerSpec(const ConfigNode& root, AttitudeTrackerSpec* spec) {
  SpecReader reader(root);
  VisitAttitudeTrackerFields(reader, *spec);
  ValidateAttitudeTrackerSpec(*spec);
}

std::string AttitudeTrackerSpecToYaml(const AttitudeTrackerSpec& spec) {
  AttitudeTrackerSpec s = spec;
  SpecYamlWriter writer;
  VisitAttitudeTrackerFields(writer, s);
  return writer.text();
}

}  // namespace sloshdock::mpc
